(** * The statement a certificate's theorem makes, in Coq's real numbers.

    This file is what a reviewer reads: the data of a certificate (configurations in exact
    rationals, as in its JSON), the stencil, the segments on which output vertices move,
    and the angle of a triangle, with the standard library's [acos] and [sqrt].  Nothing
    here is proven; the proof is in [Check.v], the data and the theorem in the generated
    file of each certificate. *)

From Coq Require Import Reals QArith Qreals ZArith List.
Import ListNotations.

(** ** The data, as in the certificate's JSON (leaf units, exact rationals) *)

Definition qpoint : Type := (Q * Q)%type.

(** The three vertices of a background triangle, counter-clockwise, right angle first. *)
Inductive vertex := V0 | V1 | V2.

Definition next (i : vertex) : vertex :=
  match i with V0 => V1 | V1 => V2 | V2 => V0 end.

(** A configuration: the background triangle and, at each of its vertices, every
    background edge incident to it, as a vector from it ([triangle] and [edges] of the
    JSON). *)
Record config := Config {
  p0 : qpoint; p1 : qpoint; p2 : qpoint;
  e0 : list qpoint; e1 : list qpoint; e2 : list qpoint }.

Definition corner (c : config) (i : vertex) : qpoint :=
  match i with V0 => p0 c | V1 => p1 c | V2 => p2 c end.

Definition edges (c : config) (i : vertex) : list qpoint :=
  match i with V0 => e0 c | V1 => e1 c | V2 => e2 c end.

(** ** The stencil (the certificate's [model.stencil] and [model.quad_rule]) *)

(** A sign pattern: the signs (-1, 0 or 1) of the cut function at vertices 0, 1, 2. *)
Definition signs : Type := (Z * Z * Z)%type.

Definition sign (s : signs) (i : vertex) : Z :=
  let '(a, b, c) := s in match i with V0 => a | V1 => b | V2 => c end.

Definition all_signs : list signs :=
  flat_map (fun a => flat_map (fun b => map (fun c => (a, b, c)) [-1; 0; 1]%Z) [-1; 0; 1]%Z)
    [-1; 0; 1]%Z.

Definition all_zero (s : signs) : bool :=
  (sign s V0 =? 0)%Z && (sign s V1 =? 0)%Z && (sign s V2 =? 0)%Z.

(** The 27 patterns, or 26 when all-zero triangles are dropped. *)
Definition patterns (keep_all_zero : bool) : list signs :=
  filter (fun s => keep_all_zero || negb (all_zero s)) all_signs.

(** An output point: a vertex of the background triangle, or the cut point of edge (i, j). *)
Inductive point_ref := Vert (i : vertex) | Cut (i j : vertex).

Definition vertex_eqb (i j : vertex) : bool :=
  match i, j with V0, V0 | V1, V1 | V2, V2 => true | _, _ => false end.

Definition ref_eqb (a b : point_ref) : bool :=
  match a, b with
  | Vert i, Vert k => vertex_eqb i k
  | Cut i j, Cut k l => vertex_eqb i k && vertex_eqb j l
  | _, _ => false
  end.

(** Walk the vertices counter-clockwise from the right-angle vertex: emit a vertex whose
    sign is <= 0, then the cut point of the edge to the next vertex when the two signs are
    strictly opposite. *)
Definition walk (s : signs) : list point_ref :=
  flat_map (fun i =>
      (if (sign s i <=? 0)%Z then [Vert i] else [])
      ++ (if (sign s i * sign s (next i) <? 0)%Z then [Cut i (next i)] else []))
    [V0; V1; V2].

(** A quadrilateral [q0 q1 q2 q3] split by the diagonal from [d1] to [d2]: the triangles
    [d1, after d1, d2] and [d2, after d2, d1], walking the quadrilateral's order. *)
Definition split_quad (d1 d2 q0 q1 q2 q3 : point_ref) : list (point_ref * point_ref * point_ref) :=
  if ref_eqb q0 d1 && ref_eqb q2 d2 then [(q0, q1, q2); (q2, q3, q0)]
  else if ref_eqb q1 d1 && ref_eqb q3 d2 then [(q1, q2, q3); (q3, q0, q1)]
  else if ref_eqb q2 d1 && ref_eqb q0 d2 then [(q2, q3, q0); (q0, q1, q2)]
  else if ref_eqb q3 d1 && ref_eqb q1 d2 then [(q3, q0, q1); (q1, q2, q3)]
  else [].

(** Three points form the output triangle, fewer give none; four (two [-], one [+]) form
    a quadrilateral, split by the diagonal from vertex 1 to the cut point of edge (2, 0)
    when the [+] is at vertex 0 (the right-angle vertex), else from vertex 0 to the cut
    point of the hypotenuse (1, 2).  The all-zero pattern gives the whole triangle when
    all-zero triangles are kept.  ([Check.v] shows that no quadrilateral falls through
    [split_quad] unsplit.) *)
Definition stencil (keep_all_zero : bool) (s : signs) : list (point_ref * point_ref * point_ref) :=
  if all_zero s then (if keep_all_zero then [(Vert V0, Vert V1, Vert V2)] else [])
  else match walk s with
       | [a; b; c] => [(a, b, c)]
       | [a; b; c; d] =>
           if (sign s V0 >? 0)%Z then split_quad (Vert V1) (Cut V2 V0) a b c d
           else split_quad (Vert V0) (Cut V1 V2) a b c d
       | _ => []
       end.

(** ** Where an output vertex can be *)

(** A vertex of sign -1 or +1 stays at its grid point [p]; a vertex of sign 0 is warped
    from [p] along one of its incident edges [e]; a cut point lies on the edge [p q]. *)
Inductive vertex_kind :=
  | Fixed (p : qpoint)
  | Warp (p e : qpoint)
  | OnEdge (p q : qpoint).

Definition kinds (c : config) (s : signs) (r : point_ref) : list vertex_kind :=
  match r with
  | Vert i => if (sign s i =? 0)%Z then map (Warp (corner c i)) (edges c i)
              else [Fixed (corner c i)]
  | Cut i j => [OnEdge (corner c i) (corner c j)]
  end.

Open Scope R_scope.

Definition point : Type := (R * R)%type.

Definition real (p : qpoint) : point := (Q2R (fst p), Q2R (snd p)).

(** The position with parameter [x] in [0, 1]: a warped vertex at [p + x alpha e] (the
    segment [p, p + alpha e]), a cut point at [p + (alpha + x (1 - 2 alpha)) (q - p)]
    (the segment [p + alpha (q - p), p + (1 - alpha) (q - p)]). *)
Definition position (alpha : Q) (v : vertex_kind) (x : R) : point :=
  let a := Q2R alpha in
  match v with
  | Fixed p => real p
  | Warp p e => (fst (real p) + x * a * fst (real e), snd (real p) + x * a * snd (real e))
  | OnEdge p q =>
      let k := a + x * (1 - 2 * a) in
      (fst (real p) + k * (fst (real q) - fst (real p)),
       snd (real p) + k * (snd (real q) - snd (real p)))
  end.

(** ** Orientation and angles *)

(** [cross A B C] is the cross product of [B - A] and [C - A]: positive exactly when
    [A B C] is counter-clockwise; [dot A B C] their dot product. *)
Definition cross (A B C : point) : R :=
  (fst B - fst A) * (snd C - snd A) - (snd B - snd A) * (fst C - fst A).

Definition dot (A B C : point) : R :=
  (fst B - fst A) * (fst C - fst A) + (snd B - snd A) * (snd C - snd A).

Definition dist (A B : point) : R :=
  sqrt ((fst B - fst A) * (fst B - fst A) + (snd B - snd A) * (snd B - snd A)).

(** The angle at [A] of the triangle [A B C], in radians. *)
Definition angle (A B C : point) : R := acos (dot A B C / (dist A B * dist A C)).

(** Counter-clockwise, and every angle at least [theta] degrees. *)
Definition good_triangle (theta : Q) (A B C : point) : Prop :=
  cross A B C > 0 /\
  angle A B C >= Q2R theta * PI / 180 /\
  angle B C A >= Q2R theta * PI / 180 /\
  angle C A B >= Q2R theta * PI / 180.

(** ** The theorem of a certificate

    For each listed configuration, each sign pattern, each output triangle of the
    stencil, each choice of the edge along which each zero vertex is warped, and every
    position of the three vertices on their segments, the triangle is good. *)
Definition min_angle_theorem (keep_all_zero : bool) (alpha theta : Q)
    (configurations : list config) : Prop :=
  forall c, In c configurations ->
  forall s, In s (patterns keep_all_zero) ->
  forall ra rb rc, In (ra, rb, rc) (stencil keep_all_zero s) ->
  forall va vb vc, In va (kinds c s ra) -> In vb (kinds c s rb) -> In vc (kinds c s rc) ->
  forall xa xb xc, 0 <= xa <= 1 -> 0 <= xb <= 1 -> 0 <= xc <= 1 ->
  good_triangle theta (position alpha va xa) (position alpha vb xb) (position alpha vc xc).

(** ** What Coq does not prove: that the list of configurations is complete

    [occurs c] is to mean: the mesher can fill a background triangle whose neighbourhood,
    mapped to leaf units by the similarity the enumeration uses (a translation, a scaling
    by a power of 2, and one of the symmetries configurations are canonicalised under), is
    the configuration [c].  That every such [c] is listed is the enumeration argument
    ([docs/enumeration.md]), checked in Python, not here; each certificate's file states
    its theorem for the mesher under this named hypothesis ([complete]).  That the
    similarity keeps orientation and angles is not proven here either. *)
Definition complete (occurs : config -> Prop) (configurations : list config) : Prop :=
  forall c, occurs c -> In c configurations.
