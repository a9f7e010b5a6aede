(** * What the 3D Coq theorems state (read this file; the rest proves it).

    A 3D certificate lists *families*: four vertex descriptors on the lattice (units
    [h/2]) and an orientation sign.  A descriptor is a fixed lattice point, a cut point
    on a lattice edge [u v] at [t] in [[a, 1 - a]], or a warped vertex [p] moved towards
    [w] by [s] in [[0, a]], with [a] the fraction the model gives that edge ([alpha] of
    the uniform model by long/short edge, [beta] of the transition clamp by edge class).
    [family_holds] says: for every choice of the parameters, the tetrahedron is strictly
    oriented with the family's sign and every one of its six dihedral angles lies in
    [[lo, hi]] degrees.

    The dihedral angle at edge [ij] (other vertices [k], [l]) is the angle between the
    normals [n1 = (Pj - Pi) x (Pk - Pi)] and [n2 = (Pj - Pi) x (Pl - Pi)]: the angle
    between the two faces' half-planes, [acos (n1 . n2 / (|n1| |n2|))]. *)

From Coq Require Import Reals QArith Qreals ZArith List.
Import ListNotations.
Open Scope R_scope.

Record point := Pt { px : R; py : R; pz : R }.

Definition vsub (a b : point) : point := Pt (px a - px b) (py a - py b) (pz a - pz b).
Definition cross (a b : point) : point :=
  Pt (py a * pz b - pz a * py b) (pz a * px b - px a * pz b) (px a * py b - py a * px b).
Definition dot (a b : point) : R := px a * px b + py a * py b + pz a * pz b.
Definition norm (a : point) : R := sqrt (dot a a).

(** [det [P1 - P0, P2 - P0, P3 - P0]]. *)
Definition orientation (p0 p1 p2 p3 : point) : R :=
  dot (vsub p1 p0) (cross (vsub p2 p0) (vsub p3 p0)).

Definition dihedral (pi pj pk pl : point) : R :=
  let e := vsub pj pi in
  let n1 := cross e (vsub pk pi) in
  let n2 := cross e (vsub pl pi) in
  acos (dot n1 n2 / (norm n1 * norm n2)).

Definition degrees (x : R) : R := x * 180 / PI.

Definition within (lo hi x : R) : Prop := lo <= degrees x <= hi.

(** Strictly oriented with sign [sg], all six dihedrals (edges 01 02 03 12 13 23) in
    [[lo, hi]] degrees. *)
Definition tet_within (sg : Z) (lo hi : R) (p0 p1 p2 p3 : point) : Prop :=
  0 < IZR sg * orientation p0 p1 p2 p3 /\
  within lo hi (dihedral p0 p1 p2 p3) /\ within lo hi (dihedral p0 p2 p1 p3) /\
  within lo hi (dihedral p0 p3 p1 p2) /\ within lo hi (dihedral p1 p2 p0 p3) /\
  within lo hi (dihedral p1 p3 p0 p2) /\ within lo hi (dihedral p2 p3 p0 p1).

(** ** Lattice descriptors *)

Definition zpt : Type := (Z * Z * Z)%type.
Definition of_z (p : zpt) : point :=
  match p with (x, y, z) => Pt (IZR x) (IZR y) (IZR z) end.
Definition lerp (a b : point) (t : R) : point :=
  Pt (px a + t * (px b - px a)) (py a + t * (py b - py a)) (pz a + t * (pz b - pz a)).

Inductive vdesc : Type :=
| Fix (p : zpt)
| Cut (u v : zpt)
| Warp (p w : zpt).

(** [X] is a position of descriptor [d] when the model gives edge [u v] the fraction
    [frac u v]. *)
Definition position (frac : zpt -> zpt -> Q) (d : vdesc) (X : point) : Prop :=
  match d with
  | Fix p => X = of_z p
  | Cut u v => exists t, Q2R (frac u v) <= t <= 1 - Q2R (frac u v) /\
                         X = lerp (of_z u) (of_z v) t
  | Warp p w => exists s, 0 <= s <= Q2R (frac p w) /\ X = lerp (of_z p) (of_z w) s
  end.

Record family := Family { sign : Z; d0 : vdesc; d1 : vdesc; d2 : vdesc; d3 : vdesc }.

Definition family_holds (frac : zpt -> zpt -> Q) (lo hi : R) (f : family) : Prop :=
  forall X0 X1 X2 X3,
    position frac (d0 f) X0 -> position frac (d1 f) X1 ->
    position frac (d2 f) X2 -> position frac (d3 f) X3 ->
    tet_within (sign f) lo hi X0 X1 X2 X3.

(** ** The fractions of the two models *)

(** The uniform model (docs/tet-model.md): [alpha_long] on a long edge ([±2 e_i]),
    [alpha_short] on any other. *)
Definition is_long (u v : zpt) : bool :=
  match u, v with
  | (x, y, z), (x', y', z') =>
      let a := Z.abs (x' - x) in let b := Z.abs (y' - y) in let c := Z.abs (z' - z) in
      ((a + b + c =? 2) && ((a =? 2) || (b =? 2) || (c =? 2)))%Z
  end.

Definition uniform_frac (al ash : Q) (u v : zpt) : Q := if is_long u v then al else ash.

(** The transition clamp T(beta) (docs/tet-surface-model.md, section 10): [beta_axis],
    [beta_face] or [beta_body] by the class of [v - u] (one, two or three nonzero
    coordinates of one magnitude); any other direction takes [beta_body]. *)
Definition edge_class (u v : zpt) : nat :=
  match u, v with
  | (x, y, z), (x', y', z') =>
      let a := Z.abs (x' - x) in let b := Z.abs (y' - y) in let c := Z.abs (z' - z) in
      let m := Z.max a (Z.max b c) in
      let same n := orb (n =? 0)%Z (n =? m)%Z in
      if (same a && same b && same c)%bool then
        (length (filter (fun n => negb (n =? 0)%Z) [a; b; c]) - 1)%nat
      else 3%nat
  end.

Definition surface_frac (b_axis b_face b_body : Q) (u v : zpt) : Q :=
  match edge_class u v with 0%nat => b_axis | 1%nat => b_face | _ => b_body end.

(** ** Completeness: a premise, not proven here

    [complete frac fams Out]: every tetrahedron of [Out] (the outputs of the mesher's
    model, for instance every output of a transition template) is the image of an
    instance of a listed family, its vertices in the family's order, under an isometry
    [g] (a linear map keeping dot products, with cross products kept up to its
    determinant [d = ±1]: the lattice's rotations and reflections), a positive scaling
    and a translation.  The Python checkers establish this by their own enumerations
    (certificates/check_tet.py, certificates/check_tet_surface.py); in Coq it is a
    hypothesis of the theorem. *)
Definition isometry (g : point -> point) (d : R) : Prop :=
  (d = 1 \/ d = -1) /\
  (forall a b, g (vsub a b) = vsub (g a) (g b)) /\
  (forall a b, dot (g a) (g b) = dot a b) /\
  (forall a b, cross (g a) (g b) =
               Pt (d * px (g (cross a b))) (d * py (g (cross a b))) (d * pz (g (cross a b)))).

Definition similar_image (c : point) (s : R) (Y X : point) : Prop :=
  X = Pt (px c + s * px Y) (py c + s * py Y) (pz c + s * pz Y).

Definition complete (frac : zpt -> zpt -> Q) (fams : list family)
    (Out : point -> point -> point -> point -> Prop) : Prop :=
  forall X0 X1 X2 X3, Out X0 X1 X2 X3 ->
    exists f g d c s Y0 Y1 Y2 Y3, In f fams /\ isometry g d /\ 0 < s /\
      position frac (d0 f) Y0 /\ position frac (d1 f) Y1 /\
      position frac (d2 f) Y2 /\ position frac (d3 f) Y3 /\
      similar_image c s (g Y0) X0 /\ similar_image c s (g Y1) X1 /\
      similar_image c s (g Y2) X2 /\ similar_image c s (g Y3) X3.
