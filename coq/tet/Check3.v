(** * The checker of a 3D certificate's families, and its soundness.

    [decide] decides one condition of one family on its whole box from the signs of the
    coefficients of the forms of [Forms3] (all of one strict sign for the orientation; [D]
    of the right sign, or [den^2 T^2 |e|^2 - num^2 D^2 >= 0], for a dihedral bound, as
    [certificates/check_tet.py]'s [decide_box]).  The box is computed here from the
    descriptors and the model's fractions ([seg]), scaled to integers by the least common
    multiple of the denominators (checked to divide).  [check_cert_sound]: a certificate
    passing [check_cert] satisfies [Spec3.family_holds] for every listed family. *)

From Coq Require Import Reals QArith Qreals ZArith List Lra Psatz Bool.
From GradedMesh Require Import Tangent.
From GradedMesh3 Require Import Spec3 Poly3 Geom3 Forms3 Tangent3.
Import ListNotations.
Open Scope R_scope.

Inductive cond := CT | CLo (e : nat) | CUp (e : nat).

(** The six edges [(i, j)] with the two other vertices [(k, l)]. *)
Definition edge (e : nat) : nat * nat * nat * nat :=
  match e with
  | O => (0, 1, 2, 3) | 1 => (0, 2, 1, 3) | 2 => (0, 3, 1, 2)
  | 3 => (1, 2, 0, 3) | 4 => (1, 3, 0, 2) | _ => (2, 3, 0, 1)
  end%nat.

Definition conds : list cond :=
  [CT; CLo 0; CLo 1; CLo 2; CLo 3; CLo 4; CLo 5; CUp 0; CUp 1; CUp 2; CUp 3; CUp 4; CUp 5]%nat.

Definition qform2 (t : Q) (P DD : pol) : pol :=
  psub (pmul (pc (Zpos (Qden t) * Zpos (Qden t))) P) (pmul (pc (Qnum t * Qnum t)) DD).
Definition qform (t : Q) (T E D : pol) : pol := qform2 t (pmul (pmul T T) E) (pmul D D).

(** Its disjunctions are [if]s, not [orb]: Coq's VM evaluates both arguments of a
    function, and the second is the costly one. *)
Definition decide (sg : Z) (tl tu : Q) (E : four (zpt * zpt)) (c : cond) : bool :=
  let h := forms E in
  let T := tform h in
  match c with
  | CT => pnonneg (psub (pmul (pc sg) T) (wprod h))
  | CLo e => let '(i, j, k, l) := edge e in
      let D := dotP (nform h i j k) (nform h i j l) in
      if pnonneg (popp D) then true else pnonneg (qform tl T (dotP (eform h i j) (eform h i j)) D)
  | CUp e => let '(i, j, k, l) := edge e in
      let D := dotP (nform h i j k) (nform h i j l) in
      if pnonneg D then true else pnonneg (qform tu T (dotP (eform h i j) (eform h i j)) D)
  end.

(** The same decisions, all thirteen at once, each product computed once and only
    when needed ([decide_all_ok]: it implies every [decide]). *)
Definition edge_ok (tl tu : Q) (h : four (pv * pol)) (T TT : pol) (e : nat) : bool :=
  let '(i, j, k, l) := edge e in
  let D := dotP (nform h i j k) (nform h i j l) in
  if pnonneg (popp D) then
    if pnonneg D then true
    else pnonneg (qform2 tu (pmul TT (dotP (eform h i j) (eform h i j))) (pmul D D))
  else if pnonneg D then
    pnonneg (qform2 tl (pmul TT (dotP (eform h i j) (eform h i j))) (pmul D D))
  else
    let P := pmul TT (dotP (eform h i j) (eform h i j)) in
    let DD := pmul D D in
    if pnonneg (qform2 tl P DD) then pnonneg (qform2 tu P DD) else false.

Definition decide_all (sg : Z) (tl tu : Q) (E : four (zpt * zpt)) : bool :=
  let h := forms E in
  let T := tform h in
  if pnonneg (psub (pmul (pc sg) T) (wprod h)) then
    let TT := pmul T T in
    forallb (edge_ok tl tu h T TT) [0; 1; 2; 3; 4; 5]%nat
  else false.

Lemma edge_ok_decide sg tl tu E e :
  edge_ok tl tu (forms E) (tform (forms E)) (pmul (tform (forms E)) (tform (forms E))) e = true ->
  decide sg tl tu E (CLo e) = true /\ decide sg tl tu E (CUp e) = true.
Proof.
  unfold edge_ok, decide, qform; destruct (edge e) as [[[i j] k] l].
  destruct (pnonneg (popp _)), (pnonneg (dotP _ _)); simpl; try (intros; split; reflexivity);
    try (intros H; rewrite H; split; reflexivity).
  destruct (pnonneg (qform2 tl _ _)); simpl; [intros H; rewrite H; split; reflexivity | discriminate].
Qed.

Lemma decide_all_ok sg tl tu E :
  decide_all sg tl tu E = true -> forall c, In c conds -> decide sg tl tu E c = true.
Proof.
  unfold decide_all; destruct (pnonneg (psub _ _)) eqn:HT; [| discriminate].
  intros H c Hc; rewrite forallb_forall in H.
  simpl in Hc; destruct Hc as [<- | Hc]; [exact HT |].
  repeat (destruct Hc as [<- | Hc];
    [apply (edge_ok_decide sg tl tu E); apply H; simpl; tauto |]).
  all: try (repeat (destruct Hc as [<- | Hc];
    [apply (edge_ok_decide sg tl tu E); apply H; simpl; tauto |])).
  all: try (destruct Hc).
Qed.

Definition Tv (Y : four point) : R := orientation (pick Y 0) (pick Y 1) (pick Y 2) (pick Y 3).
Definition Dv (Y : four point) (i j k l : nat) : R :=
  dot (cross (vsub (pick Y j) (pick Y i)) (vsub (pick Y k) (pick Y i)))
      (cross (vsub (pick Y j) (pick Y i)) (vsub (pick Y l) (pick Y i))).
Definition Ev (Y : four point) (i j : nat) : R :=
  dot (vsub (pick Y j) (pick Y i)) (vsub (pick Y j) (pick Y i)).

Definition holds (sg : Z) (tl tu : Q) (Y : four point) (c : cond) : Prop :=
  match c with
  | CT => 0 < IZR sg * Tv Y
  | CLo e => let '(i, j, k, l) := edge e in
      Dv Y i j k l <= 0 \/ Q2R tl * Q2R tl * (Dv Y i j k l * Dv Y i j k l) <= Tv Y * Tv Y * Ev Y i j
  | CUp e => let '(i, j, k, l) := edge e in
      0 <= Dv Y i j k l \/ Q2R tu * Q2R tu * (Dv Y i j k l * Dv Y i j k l) <= Tv Y * Tv Y * Ev Y i j
  end.

Lemma qform_ok t T E D :
  0 <= IZR (Zpos (Qden t) * Zpos (Qden t)) * (T * T * E) - IZR (Qnum t * Qnum t) * (D * D) ->
  Q2R t * Q2R t * (D * D) <= T * T * E.
Proof.
  unfold Q2R; rewrite !mult_IZR; intros H.
  set (n := IZR (Qnum t)) in *; set (d := IZR (Zpos (Qden t))) in *.
  assert (Hd : 0 < d) by (apply IZR_lt; reflexivity).
  replace (n * / d * (n * / d) * (D * D)) with ((n * n * (D * D)) / (d * d)) by (field; lra).
  apply (Rmult_le_reg_r (d * d)); [nra |].
  replace (n * n * (D * D) / (d * d) * (d * d)) with (n * n * (D * D)) by (field; lra).
  nra.
Qed.

Lemma decide_sound sg tl tu E v c :
  unit4 v -> decide sg tl tu E c = true -> holds sg tl tu (points E v) c.
Proof.
  intros Hv Hd; pose proof (forms_evaluate E v) as Hev; pose proof (env_ok_unit v Hv) as Hl.
  set (h := forms E) in *; set (Y := points E v) in *; set (l := env v) in *.
  destruct c as [| e | e]; unfold decide in Hd; fold h in Hd; unfold holds.
  - apply (pnonneg_ok _ l Hl) in Hd.
    rewrite ev_sub, ev_mul, ev_c, (tform_ev _ _ _ Hev), (wprod_ev _ _ _ Hev) in Hd.
    unfold Tv; lra.
  - destruct (edge e) as [[[i j] k] m].
    apply orb_true_iff in Hd; destruct Hd as [Hd | Hd]; apply (pnonneg_ok _ l Hl) in Hd.
    + left; rewrite ev_opp, ev_dotP, !(nform_ev _ _ _ _ _ _ Hev) in Hd; unfold Dv; lra.
    + right; apply qform_ok; unfold qform, qform2 in Hd.
      rewrite ev_sub, !ev_mul, !ev_c, !ev_dotP, !(nform_ev _ _ _ _ _ _ Hev),
        (eform_ev _ _ _ _ _ Hev), (tform_ev _ _ _ Hev) in Hd.
      unfold Dv, Ev, Tv; exact Hd.
  - destruct (edge e) as [[[i j] k] m].
    apply orb_true_iff in Hd; destruct Hd as [Hd | Hd]; apply (pnonneg_ok _ l Hl) in Hd.
    + left; rewrite ev_dotP, !(nform_ev _ _ _ _ _ _ Hev) in Hd; unfold Dv; lra.
    + right; apply qform_ok; unfold qform, qform2 in Hd.
      rewrite ev_sub, !ev_mul, !ev_c, !ev_dotP, !(nform_ev _ _ _ _ _ _ Hev),
        (eform_ev _ _ _ _ _ Hev), (tform_ev _ _ _ Hev) in Hd.
      unfold Dv, Ev, Tv; exact Hd.
Qed.

(** ** A positive scaling changes no condition *)

Definition spt (s : R) (p : point) : point := Pt (s * px p) (s * py p) (s * pz p).
Definition scale4 (s : R) (Y : four point) : four point :=
  match Y with (a, b, c, d) => (spt s a, spt s b, spt s c, spt s d) end.

Lemma pick_scale s Y n : pick (scale4 s Y) n = spt s (pick Y n).
Proof. destruct Y as [[[a b] c] d]; destruct n as [| [| [| n]]]; reflexivity. Qed.

Lemma holds_scale sg tl tu s Y c : 0 < s -> holds sg tl tu (scale4 s Y) c -> holds sg tl tu Y c.
Proof.
  intros Hs.
  assert (ET : Tv (scale4 s Y) = s ^ 3 * Tv Y).
  { unfold Tv; rewrite !pick_scale; destruct (pick Y 0), (pick Y 1), (pick Y 2), (pick Y 3);
      unfold orientation, dot, cross, vsub, spt; simpl; ring. }
  assert (ED : forall i j k l, Dv (scale4 s Y) i j k l = s ^ 4 * Dv Y i j k l).
  { intros; unfold Dv; rewrite !pick_scale; destruct (pick Y i), (pick Y j), (pick Y k), (pick Y l);
      unfold dot, cross, vsub, spt; simpl; ring. }
  assert (EE : forall i j, Ev (scale4 s Y) i j = s ^ 2 * Ev Y i j).
  { intros; unfold Ev; rewrite !pick_scale; destruct (pick Y i), (pick Y j);
      unfold dot, vsub, spt; simpl; ring. }
  assert (H3 : 0 < s ^ 3) by (apply pow_lt; lra).
  assert (H4 : 0 < s ^ 4) by (apply pow_lt; lra).
  assert (H8 : 0 < s ^ 8) by (apply pow_lt; lra).
  destruct c as [| e | e]; unfold holds; [| destruct (edge e) as [[[i j] k] l]..];
    rewrite ?ET, ?ED, ?EE.
  - intros H; nra.
  - intros [H | H]; [left; nra | right].
    replace (Q2R tl * Q2R tl * (s ^ 4 * Dv Y i j k l * (s ^ 4 * Dv Y i j k l)))
      with (s ^ 8 * (Q2R tl * Q2R tl * (Dv Y i j k l * Dv Y i j k l))) in H by ring.
    replace (s ^ 3 * Tv Y * (s ^ 3 * Tv Y) * (s ^ 2 * Ev Y i j))
      with (s ^ 8 * (Tv Y * Tv Y * Ev Y i j)) in H by ring.
    apply (Rmult_le_reg_l (s ^ 8)); assumption.
  - intros [H | H]; [left; nra | right].
    replace (Q2R tu * Q2R tu * (s ^ 4 * Dv Y i j k l * (s ^ 4 * Dv Y i j k l)))
      with (s ^ 8 * (Q2R tu * Q2R tu * (Dv Y i j k l * Dv Y i j k l))) in H by ring.
    replace (s ^ 3 * Tv Y * (s ^ 3 * Tv Y) * (s ^ 2 * Ev Y i j))
      with (s ^ 8 * (Tv Y * Tv Y * Ev Y i j)) in H by ring.
    apply (Rmult_le_reg_l (s ^ 8)); assumption.
Qed.

(** ** The box of a family, from the descriptors and the model's fractions *)

Definition qpt := (Q * Q * Q)%type.
Definition qz (p : zpt) : qpt := match p with (x, y, z) => (inject_Z x, inject_Z y, inject_Z z) end.
Definition qlerp (a b : qpt) (t : Q) : qpt :=
  match a, b with
  | (x, y, z), (x', y', z') =>
      (Qred (x + t * (x' - x)), Qred (y + t * (y' - y)), Qred (z + t * (z' - z)))
  end.
Definition qR (p : qpt) : point := match p with (x, y, z) => Pt (Q2R x) (Q2R y) (Q2R z) end.

(** The segment [(u = 0, u = 1)] of a descriptor. *)
Definition seg (frac : zpt -> zpt -> Q) (d : vdesc) : qpt * qpt :=
  match d with
  | Fix p => (qz p, qz p)
  | Cut u v => (qlerp (qz u) (qz v) (frac u v), qlerp (qz u) (qz v) (1 - frac u v))
  | Warp p w => (qz p, qlerp (qz p) (qz w) (frac p w))
  end.

Definition qlt (a b : Q) : bool := negb (Qle_bool b a).

Definition frac_ok (frac : zpt -> zpt -> Q) (d : vdesc) : bool :=
  match d with
  | Fix _ => true
  | Cut u v => qlt 0 (frac u v) && qlt (frac u v) (1 # 2)
  | Warp p w => qlt 0 (frac p w) && qlt (frac p w) (1 # 2)
  end.

Lemma Q2R_inject z : Q2R (inject_Z z) = IZR z.
Proof. unfold Q2R; simpl; field. Qed.

Lemma Qlt_bool_R a b : qlt a b = true -> Q2R a < Q2R b.
Proof. apply qlt_true. Qed.

Lemma qlerp_R a b t : qR (qlerp a b t) = lerp (qR a) (qR b) (Q2R t).
Proof.
  destruct a as [[x y] z], b as [[x' y'] z']; unfold qlerp, qR, lerp; cbn [px py pz].
  rewrite !Q2R_red, !Q2R_plus, !Q2R_mult, !Q2R_minus; reflexivity.
Qed.

Lemma qz_R p : qR (qz p) = of_z p.
Proof. destruct p as [[x y] z]; unfold qz, qR, of_z; rewrite !Q2R_inject; reflexivity. Qed.

Lemma seg_position frac d X :
  frac_ok frac d = true -> position frac d X ->
  exists u, 0 <= u <= 1 /\ X = lerp (qR (fst (seg frac d))) (qR (snd (seg frac d))) u.
Proof.
  destruct d as [p | u v | p w]; simpl.
  - intros _ ->; exists 0; split; [lra |]; rewrite qz_R; destruct p as [[x y] z];
      unfold lerp, of_z; simpl; f_equal; ring.
  - rewrite andb_true_iff; intros [H0 H1] [t [Ht ->]].
    apply Qlt_bool_R in H0; apply Qlt_bool_R in H1.
    replace (Q2R 0) with 0 in H0 by (unfold Q2R; simpl; field).
    replace (Q2R (1 # 2)) with (1 / 2) in H1 by (unfold Q2R; simpl; field).
    set (a := Q2R (frac u v)) in *.
    exists ((t - a) / (1 - 2 * a)); split.
    + split; [apply Rmult_le_pos; [lra | left; apply Rinv_0_lt_compat; lra] |].
      apply (Rmult_le_reg_r (1 - 2 * a)); [lra |].
      unfold Rdiv; rewrite Rmult_assoc, Rinv_l by lra; lra.
    + rewrite !qlerp_R, !qz_R, Q2R_minus.
      replace (Q2R 1) with 1 by (unfold Q2R; simpl; field); fold a.
      destruct u as [[x y] z], v as [[x' y'] z']; unfold lerp, of_z; simpl; f_equal; field; lra.
  - rewrite andb_true_iff; intros [H0 H1] [s [Hs ->]].
    apply Qlt_bool_R in H0; apply Qlt_bool_R in H1.
    replace (Q2R 0) with 0 in H0 by (unfold Q2R; simpl; field).
    set (a := Q2R (frac p w)) in *.
    exists (s / a); split.
    + split; [apply Rmult_le_pos; [lra | left; apply Rinv_0_lt_compat; lra] |].
      apply (Rmult_le_reg_r a); [lra |].
      unfold Rdiv; rewrite Rmult_assoc, Rinv_l by lra; lra.
    + rewrite !qlerp_R, !qz_R; fold a.
      destruct p as [[x y] z], w as [[x' y'] z']; unfold lerp, of_z; simpl; f_equal; field; lra.
Qed.

(** ** Integer ends: every coordinate times one positive integer [S] *)

Definition qcoords (p : qpt) : list Q := match p with (x, y, z) => [x; y; z] end.
Definition all_coords (Q4 : four (qpt * qpt)) : list Q :=
  match Q4 with
  | (e0, e1, e2, e3) =>
      qcoords (fst e0) ++ qcoords (snd e0) ++ qcoords (fst e1) ++ qcoords (snd e1) ++
      qcoords (fst e2) ++ qcoords (snd e2) ++ qcoords (fst e3) ++ qcoords (snd e3)
  end.
Definition scale_of (Q4 : four (qpt * qpt)) : Z :=
  fold_left (fun s q => Z.lcm s (Zpos (Qden q))) (all_coords Q4) 1%Z.
Definition divides_all (S : Z) (Q4 : four (qpt * qpt)) : bool :=
  forallb (fun q => (S mod Zpos (Qden q) =? 0)%Z) (all_coords Q4).

Definition zsc (S : Z) (q : Q) : Z := (Qnum q * (S / Zpos (Qden q)))%Z.
Definition zpt_sc (S : Z) (p : qpt) : zpt := match p with (x, y, z) => (zsc S x, zsc S y, zsc S z) end.
Definition int_ends (S : Z) (Q4 : four (qpt * qpt)) : four (zpt * zpt) :=
  match Q4 with
  | (e0, e1, e2, e3) =>
      ((zpt_sc S (fst e0), zpt_sc S (snd e0)), (zpt_sc S (fst e1), zpt_sc S (snd e1)),
       (zpt_sc S (fst e2), zpt_sc S (snd e2)), (zpt_sc S (fst e3), zpt_sc S (snd e3)))
  end.

Lemma zsc_R S q : (S mod Zpos (Qden q) = 0)%Z -> IZR (zsc S q) = IZR S * Q2R q.
Proof.
  intros H; unfold zsc, Q2R.
  assert (E : S = (Zpos (Qden q) * (S / Zpos (Qden q)))%Z) by (apply Z.div_exact; [discriminate | exact H]).
  rewrite mult_IZR; rewrite E at 2; rewrite mult_IZR.
  field; apply IZR_neq; discriminate.
Qed.

Lemma zpt_sc_R S p :
  forallb (fun q => (S mod Zpos (Qden q) =? 0)%Z) (qcoords p) = true ->
  of_z (zpt_sc S p) = spt (IZR S) (qR p).
Proof.
  destruct p as [[x y] z]; simpl; rewrite !andb_true_iff, !Z.eqb_eq; intros [Hx [Hy [Hz _]]].
  unfold of_z, spt; simpl; rewrite !zsc_R by assumption; reflexivity.
Qed.

Definition real_points (Q4 : four (qpt * qpt)) (v : four R) : four point :=
  match Q4, v with
  | (e0, e1, e2, e3), (v0, v1, v2, v3) =>
      (lerp (qR (fst e0)) (qR (snd e0)) v0, lerp (qR (fst e1)) (qR (snd e1)) v1,
       lerp (qR (fst e2)) (qR (snd e2)) v2, lerp (qR (fst e3)) (qR (snd e3)) v3)
  end.

Lemma lerp_scale s a b u : lerp (spt s a) (spt s b) u = spt s (lerp a b u).
Proof. unfold lerp, spt; simpl; f_equal; ring. Qed.

Lemma int_points S Q4 v : divides_all S Q4 = true ->
  points (int_ends S Q4) v = scale4 (IZR S) (real_points Q4 v).
Proof.
  destruct Q4 as [[[e0 e1] e2] e3], v as [[[v0 v1] v2] v3].
  unfold divides_all, all_coords; rewrite !forallb_app, !andb_true_iff.
  intros [H0 [H1 [H2 [H3 [H4 [H5 [H6 H7]]]]]]]; simpl.
  rewrite !zpt_sc_R, !lerp_scale by assumption; reflexivity.
Qed.

(** ** One family *)

Definition fam_segs (frac : zpt -> zpt -> Q) (f : family) : four (qpt * qpt) :=
  (seg frac (d0 f), seg frac (d1 f), seg frac (d2 f), seg frac (d3 f)).

Definition check_family (frac : zpt -> zpt -> Q) (tl tu : Q) (f : family) : bool :=
  let Q4 := fam_segs frac f in
  let S := scale_of Q4 in
  frac_ok frac (d0 f) && frac_ok frac (d1 f) && frac_ok frac (d2 f) && frac_ok frac (d3 f) &&
  (0 <? S)%Z && divides_all S Q4 &&
  decide_all (sign f) tl tu (int_ends S Q4).

Lemma check_family_holds frac tl tu f X0 X1 X2 X3 :
  check_family frac tl tu f = true ->
  position frac (d0 f) X0 -> position frac (d1 f) X1 ->
  position frac (d2 f) X2 -> position frac (d3 f) X3 ->
  forall c, In c conds -> holds (sign f) tl tu (X0, X1, X2, X3) c.
Proof.
  unfold check_family; rewrite !andb_true_iff, Z.ltb_lt.
  intros [[[[[[F0 F1] F2] F3] HS] Hdiv] Hall] P0 P1 P2 P3 c Hc.
  pose proof (decide_all_ok _ _ _ _ Hall) as Hall'.
  destruct (seg_position _ _ _ F0 P0) as [u0 [U0 E0]].
  destruct (seg_position _ _ _ F1 P1) as [u1 [U1 E1]].
  destruct (seg_position _ _ _ F2 P2) as [u2 [U2 E2]].
  destruct (seg_position _ _ _ F3 P3) as [u3 [U3 E3]].
  set (v := (u0, u1, u2, u3)).
  assert (Hv : unit4 v) by (intros [| [| [| n]]]; simpl; assumption).
  pose proof (decide_sound _ _ _ _ _ _ Hv (Hall' c Hc)) as H.
  rewrite int_points in H by exact Hdiv.
  apply holds_scale in H; [| apply IZR_lt; exact HS].
  replace (X0, X1, X2, X3) with (real_points (fam_segs frac f) v)
    by (unfold real_points, fam_segs, v; rewrite E0, E1, E2, E3; reflexivity).
  exact H.
Qed.

(** ** Subdivided conditions: the certificate's leaves, as a bisection tree

    A condition's leaves (dyadic boxes [[j / 2^k, (j + 1) / 2^k]] per moving vertex) are
    hints: [chk] starts from the whole box; a box that is a listed leaf is decided, any
    other is bisected (its widest moving axis, lowest index first) when a listed leaf lies
    inside it, else the condition fails.  So the decided leaves cover the whole box by
    construction ([chk_sound]), whatever the list holds. *)

Definition dyad := (nat * Z)%type.
Fixpoint pow2 (k : nat) : positive := match k with O => 1%positive | S k => xO (pow2 k) end.
Definition dlo (d : dyad) : Q := Qmake (snd d) (pow2 (fst d)).
Definition dhi (d : dyad) : Q := Qmake (snd d + 1) (pow2 (fst d)).

Definition moving (d : vdesc) : bool := match d with Fix _ => false | _ => true end.
Definition moves (f : family) : four bool := (moving (d0 f), moving (d1 f), moving (d2 f), moving (d3 f)).

Definition dyad_eqb (a b : dyad) : bool := (Nat.eqb (fst a) (fst b) && Z.eqb (snd a) (snd b))%bool.
Definition box_eqb (a b : four dyad) : bool :=
  dyad_eqb (pick a 0) (pick b 0) && dyad_eqb (pick a 1) (pick b 1) &&
  dyad_eqb (pick a 2) (pick b 2) && dyad_eqb (pick a 3) (pick b 3).
(** [a] lies in [b]. *)
Definition dyad_in (a b : dyad) : bool :=
  (Nat.leb (fst b) (fst a) && Z.eqb (Z.shiftr (snd a) (Z.of_nat (fst a - fst b))) (snd b))%bool.
Definition box_in (a b : four dyad) : bool :=
  dyad_in (pick a 0) (pick b 0) && dyad_in (pick a 1) (pick b 1) &&
  dyad_in (pick a 2) (pick b 2) && dyad_in (pick a 3) (pick b 3).

Definition set4 {A : Type} (h : four A) (n : nat) (x : A) : four A :=
  match h with
  | (a, b, c, d) => match n with
                    | O => (x, b, c, d) | 1 => (a, x, c, d) | 2 => (a, b, x, d) | _ => (a, b, c, x)
                    end
  end%nat.

(** The axis to bisect: the moving vertex of least [k], lowest index first. *)
Definition widest (mv : four bool) (b : four dyad) : option nat :=
  fold_left (fun acc n =>
    if pick mv n then
      match acc with
      | None => Some n
      | Some m => if Nat.ltb (fst (pick b n)) (fst (pick b m)) then Some n else Some m
      end
    else acc) [0; 1; 2; 3]%nat None.

Definition halves (b : four dyad) (n : nat) : four dyad * four dyad :=
  let (k, j) := pick b n in (set4 b n (S k, 2 * j)%Z, set4 b n (S k, 2 * j + 1)%Z).

Definition sub_seg (e : qpt * qpt) (d : dyad) : qpt * qpt :=
  (qlerp (fst e) (snd e) (dlo d), qlerp (fst e) (snd e) (dhi d)).
Definition box_segs (Q4 : four (qpt * qpt)) (b : four dyad) : four (qpt * qpt) :=
  match Q4 with
  | (e0, e1, e2, e3) =>
      (sub_seg e0 (pick b 0), sub_seg e1 (pick b 1), sub_seg e2 (pick b 2), sub_seg e3 (pick b 3))
  end.

Definition decide_box (sg : Z) (tl tu : Q) (Q4 : four (qpt * qpt)) (c : cond) (b : four dyad) : bool :=
  let Q' := box_segs Q4 b in
  let S := scale_of Q' in
  if (0 <? S)%Z then if divides_all S Q' then decide sg tl tu (int_ends S Q') c else false
  else false.

Fixpoint chk (fuel : nat) (mv : four bool) (hints : list (four dyad)) (sg : Z) (tl tu : Q)
    (Q4 : four (qpt * qpt)) (c : cond) (b : four dyad) : bool :=
  if existsb (box_eqb b) hints then decide_box sg tl tu Q4 c b
  else match fuel with
       | O => false
       | S f =>
           if existsb (fun h => box_in h b) hints then
             match widest mv b with
             | None => false
             | Some n => let (b1, b2) := halves b n in
                         (chk f mv hints sg tl tu Q4 c b1 && chk f mv hints sg tl tu Q4 c b2)%bool
             end
           else false
       end.

Definition in_dyad (d : dyad) (u : R) : Prop := Q2R (dlo d) <= u <= Q2R (dhi d).
Definition in_box (mv : four bool) (b : four dyad) (u : four R) : Prop :=
  forall n, (pick mv n = true -> in_dyad (pick b n) (pick u n)) /\ 0 <= pick u n <= 1.

Lemma pow2_R k : IZR (Zpos (pow2 (S k))) = 2 * IZR (Zpos (pow2 k)).
Proof. simpl; rewrite Pos2Z.inj_xO, mult_IZR; reflexivity. Qed.

Lemma pow2_pos k : 0 < IZR (Zpos (pow2 k)).
Proof. apply IZR_lt; reflexivity. Qed.

Lemma dyad_R d : Q2R (dlo d) = IZR (snd d) / IZR (Zpos (pow2 (fst d))) /\
                 Q2R (dhi d) = (IZR (snd d) + 1) / IZR (Zpos (pow2 (fst d))).
Proof. unfold dlo, dhi, Q2R; simpl; rewrite plus_IZR; split; reflexivity. Qed.

Lemma dlo_lt_dhi d : Q2R (dlo d) < Q2R (dhi d).
Proof.
  destruct (dyad_R d) as [-> ->]; pose proof (pow2_pos (fst d)).
  unfold Rdiv; apply Rmult_lt_compat_r; [apply Rinv_0_lt_compat |]; lra.
Qed.

Lemma halves_cover d u : in_dyad d u ->
  in_dyad (S (fst d), 2 * snd d)%Z u \/ in_dyad (S (fst d), 2 * snd d + 1)%Z u.
Proof.
  destruct d as [k j]; unfold in_dyad, dlo, dhi, Q2R; cbn [fst snd Qnum Qden].
  rewrite pow2_R, ?plus_IZR, ?mult_IZR.
  pose proof (pow2_pos k); set (p := IZR (Zpos (pow2 k))) in *.
  intros [A B].
  destruct (Rle_dec u ((2 * IZR j + 1) * / (2 * p))) as [C | C]; [left | right]; split.
  - replace (2 * IZR j * / (2 * p)) with (IZR j * / p) by (field; lra); lra.
  - lra.
  - lra.
  - replace ((2 * IZR j + 1 + 1) * / (2 * p)) with ((IZR j + 1) * / p) by (field; lra); lra.
Qed.

Definition idx (n : nat) : nat := match n with O => 0 | 1 => 1 | 2 => 2 | _ => 3 end%nat.

Lemma pick_set4 {A : Type} (h : four A) n m x :
  pick (set4 h n x) m = if Nat.eqb (idx n) (idx m) then x else pick h m.
Proof.
  destruct h as [[[a b] c] d]; destruct n as [| [| [| n]]]; destruct m as [| [| [| m]]];
    reflexivity.
Qed.

Lemma halves_in mv b n u : in_box mv b u ->
  in_box mv (fst (halves b n)) u \/ in_box mv (snd (halves b n)) u.
Proof.
  intros H; unfold halves; destruct (pick b n) as [k j] eqn:E; simpl.
  destruct (H n) as [Hn Hu].
  destruct (pick mv n) eqn:M.
  - destruct (halves_cover (k, j) (pick u n)) as [C | C]; [rewrite <- E; apply Hn; reflexivity | left | right];
      intros m; rewrite pick_set4; destruct (H m) as [Hm Hum];
      destruct (Nat.eqb (idx n) (idx m)) eqn:Q; split; auto;
      intros _; apply Nat.eqb_eq in Q;
      (assert (Ep : pick u m = pick u n) by
        (destruct u as [[[? ?] ?] ?]; destruct n as [| [| [| ?]]]; destruct m as [| [| [| ?]]];
         simpl in Q; try lia; reflexivity)); rewrite Ep; exact C.
  - left; intros m; rewrite pick_set4; destruct (H m) as [Hm Hum]; split; auto.
    destruct (Nat.eqb (idx n) (idx m)) eqn:Q; auto.
    intros Mm; apply Nat.eqb_eq in Q; exfalso.
    assert (pick mv m = pick mv n) by
      (destruct mv as [[[? ?] ?] ?]; destruct n as [| [| [| ?]]]; destruct m as [| [| [| ?]]];
       simpl in Q; try lia; reflexivity).
    congruence.
Qed.

Definition seg_fixed (mv : four bool) (Q4 : four (qpt * qpt)) : Prop :=
  forall n, pick mv n = false -> qR (fst (pick Q4 n)) = qR (snd (pick Q4 n)).

Lemma sub_seg_point e d u : in_dyad d u ->
  lerp (qR (fst e)) (qR (snd e)) u =
  lerp (qR (fst (sub_seg e d))) (qR (snd (sub_seg e d))) ((u - Q2R (dlo d)) / (Q2R (dhi d) - Q2R (dlo d))).
Proof.
  intros _; pose proof (dlo_lt_dhi d); unfold sub_seg; simpl; rewrite !qlerp_R.
  destruct (qR (fst e)), (qR (snd e)); unfold lerp; simpl; f_equal; field; lra.
Qed.

Lemma sub_seg_fixed e d v : qR (fst e) = qR (snd e) ->
  lerp (qR (fst e)) (qR (snd e)) v = lerp (qR (fst (sub_seg e d))) (qR (snd (sub_seg e d))) 0.
Proof.
  intros E; unfold sub_seg; simpl; rewrite !qlerp_R, <- E.
  destruct (qR (fst e)); unfold lerp; simpl; f_equal; ring.
Qed.

Lemma unit_of_dyad d u : in_dyad d u ->
  0 <= (u - Q2R (dlo d)) / (Q2R (dhi d) - Q2R (dlo d)) <= 1.
Proof.
  unfold in_dyad; intros [A B]; pose proof (dlo_lt_dhi d); split.
  - apply Rmult_le_pos; [lra | left; apply Rinv_0_lt_compat; lra].
  - apply (Rmult_le_reg_r (Q2R (dhi d) - Q2R (dlo d))); [lra |].
    unfold Rdiv; rewrite Rmult_assoc, Rinv_l by lra; lra.
Qed.

Lemma decide_box_sound sg tl tu mv Q4 c b u :
  seg_fixed mv Q4 -> in_box mv b u -> decide_box sg tl tu Q4 c b = true ->
  holds sg tl tu (real_points Q4 u) c.
Proof.
  intros Hf Hb; unfold decide_box.
  destruct (0 <? scale_of (box_segs Q4 b))%Z eqn:HS; [| discriminate].
  destruct (divides_all _ _) eqn:Hdiv; [| discriminate].
  intros Hd; apply Z.ltb_lt in HS.
  set (loc n := if pick mv n then (pick u n - Q2R (dlo (pick b n))) /
                                  (Q2R (dhi (pick b n)) - Q2R (dlo (pick b n))) else 0).
  set (v := (loc 0%nat, loc 1%nat, loc 2%nat, loc 3%nat)).
  assert (Hv : unit4 v).
  { intros n; destruct (Hb n) as [Hn _]; assert (pick v n = loc n) as ->
      by (destruct n as [| [| [| n]]]; reflexivity).
    unfold loc; destruct (pick mv n); [apply unit_of_dyad, Hn; reflexivity | lra]. }
  pose proof (decide_sound _ _ _ _ _ _ Hv Hd) as H.
  rewrite int_points in H by exact Hdiv.
  apply holds_scale in H; [| apply IZR_lt; exact HS].
  replace (real_points Q4 u) with (real_points (box_segs Q4 b) v); [exact H |].
  assert (P : forall n, lerp (qR (fst (pick Q4 n))) (qR (snd (pick Q4 n))) (pick u n) =
                        lerp (qR (fst (sub_seg (pick Q4 n) (pick b n))))
                             (qR (snd (sub_seg (pick Q4 n) (pick b n)))) (loc n)).
  { intros n; unfold loc; destruct (pick mv n) eqn:M.
    - apply sub_seg_point; exact (proj1 (Hb n) M).
    - apply sub_seg_fixed; exact (Hf n M). }
  destruct Q4 as [[[e0 e1] e2] e3], u as [[[u0 u1] u2] u3].
  unfold real_points, box_segs, v; simpl pick in P |- *; simpl fst; simpl snd.
  rewrite (P 0%nat), (P 1%nat), (P 2%nat), (P 3%nat); reflexivity.
Qed.

Lemma chk_sound fuel mv hints sg tl tu Q4 c : seg_fixed mv Q4 ->
  forall b u, in_box mv b u -> chk fuel mv hints sg tl tu Q4 c b = true ->
  holds sg tl tu (real_points Q4 u) c.
Proof.
  intros Hf; induction fuel as [| f IH]; intros b u Hb; simpl.
  - destruct (existsb _ _); [exact (decide_box_sound sg tl tu mv Q4 c b u Hf Hb) | discriminate].
  - destruct (existsb (box_eqb b) hints); [exact (decide_box_sound sg tl tu mv Q4 c b u Hf Hb) |].
    destruct (existsb _ hints); [| discriminate].
    destruct (widest mv b) as [n |]; [| discriminate].
    pose proof (halves_in mv b n u Hb) as Hh; destruct (halves b n) as [b1 b2]; simpl in Hh.
    rewrite andb_true_iff; intros [H1 H2].
    destruct Hh as [Hh | Hh]; [exact (IH _ _ Hh H1) | exact (IH _ _ Hh H2)].
Qed.

(** A family with leaves: [hints] gives, per condition listed, its leaves over the moving
    vertices (in their order); a condition not listed is decided on the whole box. *)
Definition expand (mv : four bool) (h : list dyad) : option (four dyad) :=
  let step (acc : option (list dyad * list dyad)) (n : nat) :=
    match acc with
    | None => None
    | Some (out, rest) =>
        if pick mv n then match rest with [] => None | d :: r => Some (out ++ [d], r) end
        else Some (out ++ [(0%nat, 0%Z)], rest)
    end in
  match fold_left step [0; 1; 2; 3]%nat (Some ([], h)) with
  | Some ([a; b; c; d], []) => Some (a, b, c, d)
  | _ => None
  end.

Definition whole : four dyad := ((0%nat, 0%Z), (0%nat, 0%Z), (0%nat, 0%Z), (0%nat, 0%Z)).

Definition cond_eqb (a b : cond) : bool :=
  match a, b with
  | CT, CT => true | CLo e, CLo e' => Nat.eqb e e' | CUp e, CUp e' => Nat.eqb e e' | _, _ => false
  end.

Definition hints_of (mv : four bool) (hs : list (cond * list (list dyad))) (c : cond) : list (four dyad) :=
  match find (fun p => cond_eqb (fst p) c) hs with
  | None => [whole]
  | Some (_, leaves) => fold_right (fun h acc => match expand mv h with Some b => b :: acc | None => acc end) [] leaves
  end.

Definition check_family_leaves (frac : zpt -> zpt -> Q) (tl tu : Q) (f : family)
    (hs : list (cond * list (list dyad))) : bool :=
  let Q4 := fam_segs frac f in
  let mv := moves f in
  frac_ok frac (d0 f) && frac_ok frac (d1 f) && frac_ok frac (d2 f) && frac_ok frac (d3 f) &&
  forallb (fun c => chk 200 mv (hints_of mv hs c) (sign f) tl tu Q4 c whole) conds.

Lemma fam_segs_fixed frac f : seg_fixed (moves f) (fam_segs frac f).
Proof.
  intros n; destruct f as [sg a b c d]; unfold moves, fam_segs;
    destruct n as [| [| [| n]]]; simpl; [destruct a | destruct b | destruct c | destruct d];
    simpl; try discriminate; reflexivity.
Qed.

Lemma check_family_leaves_holds frac tl tu f hs X0 X1 X2 X3 :
  check_family_leaves frac tl tu f hs = true ->
  position frac (d0 f) X0 -> position frac (d1 f) X1 ->
  position frac (d2 f) X2 -> position frac (d3 f) X3 ->
  forall c, In c conds -> holds (sign f) tl tu (X0, X1, X2, X3) c.
Proof.
  unfold check_family_leaves; rewrite !andb_true_iff, forallb_forall.
  intros [[[[F0 F1] F2] F3] Hall] P0 P1 P2 P3 c Hc.
  destruct (seg_position _ _ _ F0 P0) as [u0 [U0 E0]].
  destruct (seg_position _ _ _ F1 P1) as [u1 [U1 E1]].
  destruct (seg_position _ _ _ F2 P2) as [u2 [U2 E2]].
  destruct (seg_position _ _ _ F3 P3) as [u3 [U3 E3]].
  set (u := (u0, u1, u2, u3)).
  assert (Hb : in_box (moves f) whole u).
  { intros n; assert (Hu : 0 <= pick u n <= 1) by (destruct n as [| [| [| n]]]; simpl; assumption).
    split; [| exact Hu]; intros _; unfold in_dyad.
    replace (pick whole n) with (0%nat, 0%Z) by (destruct n as [| [| [| n]]]; reflexivity).
    unfold dlo, dhi, Q2R; simpl; replace (IZR 0 * / 1) with 0 by (field; lra);
      replace (IZR 1 * / 1) with 1 by field; exact Hu. }
  pose proof (chk_sound _ _ _ _ _ _ _ _ (fam_segs_fixed frac f) whole u Hb (Hall c Hc)) as H.
  replace (X0, X1, X2, X3) with (real_points (fam_segs frac f) u)
    by (unfold real_points, fam_segs, u; rewrite E0, E1, E2, E3; reflexivity).
  exact H.
Qed.

(** ** From the thirteen conditions to the angles in degrees *)

(** [Tangent.tan_check] (20 digits, fast) first, else, for a tangent stated to more
    than 20 digits, [Tangent3.tan_check3]. *)
Definition tan_ok (th t : Q) : bool :=
  if tan_check th t then true
  else if (10 ^ 20 <? Zpos (Qden t))%Z then tan_check3 th t else false.

Lemma tan_ok_sound th t : tan_ok th t = true -> tan (Q2R th * PI / 180) <= Q2R t.
Proof.
  unfold tan_ok; destruct (tan_check th t) eqn:E;
    [intros _; apply tan_check_sound, E |].
  destruct (10 ^ 20 <? Zpos (Qden t))%Z; [apply tan_check3_sound | discriminate].
Qed.

Definition bounds_ok (lo hi tl tu : Q) : bool :=
  qlt 0 lo && qlt lo 90 && qlt 90 hi && qlt hi 180 && qlt 0 tl && qlt 0 tu &&
  tan_ok lo tl && tan_ok (180 - hi) tu.

Lemma Q2R_lit (n : Z) : Q2R (inject_Z n) = IZR n.
Proof. apply Q2R_inject. Qed.

Lemma angle_of_tan th t :
  qlt 0 th = true -> qlt th 90 = true -> tan_ok th t = true ->
  Q2R th * PI / 180 <= atan (Q2R t).
Proof.
  intros H0 H90 Ht; apply qlt_true in H0; apply qlt_true in H90; apply tan_ok_sound in Ht.
  replace (Q2R 0) with 0 in H0 by (unfold Q2R; simpl; field).
  replace (Q2R 90) with 90 in H90 by (unfold Q2R; simpl; field).
  pose proof PI_RGT_0.
  assert (Hy : - (PI / 2) < Q2R th * PI / 180 < PI / 2).
  { split; [| replace (PI / 2) with (90 * PI / 180) by field];
      unfold Rdiv; apply Rmult_lt_compat_r || idtac; nra. }
  rewrite <- (atan_tan _ Hy) at 1; apply atan_le; exact Ht.
Qed.

Lemma within_of lo hi tl tu x :
  bounds_ok lo hi tl tu = true -> atan (Q2R tl) <= x <= PI - atan (Q2R tu) ->
  within (Q2R lo) (Q2R hi) x.
Proof.
  unfold bounds_ok; rewrite !andb_true_iff.
  intros [[[[[[[L0 L90] H90] H180] T0] U0] Tl] Tu] [Hx1 Hx2].
  pose proof (angle_of_tan _ _ L0 L90 Tl) as A.
  assert (B : Q2R (180 - hi) * PI / 180 <= atan (Q2R tu)).
  { apply angle_of_tan; [| | exact Tu]; unfold qlt in *; rewrite negb_true_iff in *;
      apply Bool.not_true_iff_false; rewrite Qle_bool_iff;
      apply Bool.not_true_iff_false in H90, H180; rewrite Qle_bool_iff in H90, H180;
      intro; [apply H180 | apply H90]; lra || (unfold Qle in *; simpl in *; lia). }
  rewrite Q2R_minus in B; replace (Q2R 180) with 180 in B by (unfold Q2R; simpl; field).
  pose proof PI_RGT_0; unfold within, degrees; split.
  - apply (Rmult_le_reg_r (PI / 180)); [lra |].
    replace (x * 180 / PI * (PI / 180)) with x by (field; lra).
    replace (Q2R lo * (PI / 180)) with (Q2R lo * PI / 180) by (unfold Rdiv; ring); lra.
  - apply (Rmult_le_reg_r (PI / 180)); [lra |].
    replace (x * 180 / PI * (PI / 180)) with x by (field; lra).
    assert (E : (180 - Q2R hi) * PI / 180 = PI - Q2R hi * (PI / 180)) by field.
    lra.
Qed.

Ltac in_conds := unfold conds; simpl; repeat (first [left; reflexivity | right]).

Lemma tet_within_of sg lo hi tl tu Y0 Y1 Y2 Y3 :
  bounds_ok lo hi tl tu = true ->
  (forall c, In c conds -> holds sg tl tu (Y0, Y1, Y2, Y3) c) ->
  tet_within sg (Q2R lo) (Q2R hi) Y0 Y1 Y2 Y3.
Proof.
  intros B H.
  assert (Htl : 0 < Q2R tl /\ 0 < Q2R tu).
  { unfold bounds_ok in B; rewrite !andb_true_iff in B.
    destruct B as [[[[[[[_ _] _] _] T0] U0] _] _].
    apply qlt_true in T0; apply qlt_true in U0.
    replace (Q2R 0) with 0 in T0, U0 by (unfold Q2R; simpl; field); lra. }
  destruct Htl as [Htl Htu].
  assert (HT := H CT ltac:(in_conds)); simpl in HT; unfold Tv in HT; simpl in HT.
  set (T := orientation Y0 Y1 Y2 Y3) in *.
  assert (T0 : T <> 0) by (intro E; rewrite E in HT; lra).
  assert (Edge : forall e, In (CLo e) conds -> In (CUp e) conds ->
    let '(i, j, k, l) := edge e in
    let Y := (Y0, Y1, Y2, Y3) in
    dot (vsub (pick Y j) (pick Y i)) (cross (vsub (pick Y k) (pick Y i)) (vsub (pick Y l) (pick Y i))) *
    dot (vsub (pick Y j) (pick Y i)) (cross (vsub (pick Y k) (pick Y i)) (vsub (pick Y l) (pick Y i))) = T * T ->
    within (Q2R lo) (Q2R hi) (dihedral (pick Y i) (pick Y j) (pick Y k) (pick Y l))).
  { intros e Hlo Hup; pose proof (H _ Hlo) as L; pose proof (H _ Hup) as U; simpl in L, U.
    destruct (edge e) as [[[i j] k] l]; intros Y HL.
    apply (within_of lo hi tl tu _ B); split.
    - apply (dihedral_lo _ _ _ _ T); auto.
    - apply (dihedral_up _ _ _ _ T); auto. }
  unfold tet_within; split; [exact HT |].
  pose proof (Edge 0%nat) as E0; pose proof (Edge 1%nat) as E1; pose proof (Edge 2%nat) as E2;
    pose proof (Edge 3%nat) as E3; pose proof (Edge 4%nat) as E4; pose proof (Edge 5%nat) as E5.
  simpl in E0, E1, E2, E3, E4, E5.
  split; [| split; [| split; [| split; [| split]]]];
    [apply E0 | apply E1 | apply E2 | apply E3 | apply E4 | apply E5];
    try in_conds; unfold T, orientation, dot, cross, vsub; destruct Y0, Y1, Y2, Y3;
    simpl; ring.
Qed.

(** ** A certificate *)

Definition fdata := (family * list (cond * list (list dyad)))%type.

(** A family without leaves is decided at once on its whole box ([check_family]); one
    with leaves condition by condition ([check_family_leaves]). *)
Definition check_one (frac : zpt -> zpt -> Q) (tl tu : Q) (d : fdata) : bool :=
  match snd d with
  | [] => check_family frac tl tu (fst d)
  | hs => check_family_leaves frac tl tu (fst d) hs
  end.

Definition check_cert (frac : zpt -> zpt -> Q) (lo hi tl tu : Q) (data : list fdata) : bool :=
  bounds_ok lo hi tl tu && forallb (check_one frac tl tu) data.

Theorem check_cert_sound frac lo hi tl tu data :
  check_cert frac lo hi tl tu data = true ->
  forall f, In f (map fst data) -> family_holds frac (Q2R lo) (Q2R hi) f.
Proof.
  unfold check_cert; rewrite andb_true_iff, forallb_forall; intros [B Hf] f Hin.
  apply in_map_iff in Hin; destruct Hin as [[f' hs] [<- Hin]].
  intros X0 X1 X2 X3 P0 P1 P2 P3.
  apply (tet_within_of _ _ _ tl tu _ _ _ _ B).
  pose proof (Hf _ Hin) as H; unfold check_one in H; simpl in H |- *.
  destruct hs as [| h hs].
  - apply (check_family_holds frac tl tu f'); auto.
  - apply (check_family_leaves_holds frac tl tu f' (h :: hs)); auto.
Qed.

(** ** Similar images, and the theorem with completeness as its premise *)

Lemma similar_vsub c s Y0 Y1 X0 X1 :
  similar_image c s Y0 X0 -> similar_image c s Y1 X1 -> vsub X1 X0 = spt s (vsub Y1 Y0).
Proof. unfold similar_image; intros -> ->; unfold vsub, spt; simpl; f_equal; ring. Qed.

Lemma cross_spt s a b : cross (spt s a) (spt s b) = spt (s * s) (cross a b).
Proof. unfold cross, spt; simpl; f_equal; ring. Qed.

Lemma dot_spt s a b : dot (spt s a) (spt s b) = s * s * dot a b.
Proof. unfold dot, spt; simpl; ring. Qed.

Lemma norm_spt s a : 0 <= s -> norm (spt s a) = s * norm a.
Proof.
  intros Hs; unfold norm; rewrite dot_spt, sqrt_mult_alt by (apply Rmult_le_pos; assumption).
  rewrite sqrt_square by assumption; reflexivity.
Qed.

Lemma dihedral_similar c s Yi Yj Yk Yl Xi Xj Xk Xl : 0 < s ->
  similar_image c s Yi Xi -> similar_image c s Yj Xj -> similar_image c s Yk Xk ->
  similar_image c s Yl Xl -> dihedral Xi Xj Xk Xl = dihedral Yi Yj Yk Yl.
Proof.
  intros Hs Hi Hj Hk Hl; unfold dihedral.
  rewrite (similar_vsub _ _ _ _ _ _ Hi Hj), (similar_vsub _ _ _ _ _ _ Hi Hk),
    (similar_vsub _ _ _ _ _ _ Hi Hl), !cross_spt, dot_spt, !norm_spt by nra.
  f_equal.
  set (D := dot _ _); set (n1 := norm _); set (n2 := norm _).
  destruct (Req_dec (n1 * n2) 0) as [Z | Z].
  - replace (s * s * n1 * (s * s * n2)) with ((s * s) * (s * s) * (n1 * n2)) by ring.
    rewrite Z, Rmult_0_r; unfold Rdiv; rewrite Rinv_0; ring.
  - assert (n1 <> 0) by (intro E; apply Z; rewrite E; ring).
    assert (n2 <> 0) by (intro E; apply Z; rewrite E; ring).
    assert (s <> 0) by lra.
    field; repeat split; assumption.
Qed.

Lemma tet_within_similar sg lo hi c s Y0 Y1 Y2 Y3 X0 X1 X2 X3 : 0 < s ->
  similar_image c s Y0 X0 -> similar_image c s Y1 X1 -> similar_image c s Y2 X2 ->
  similar_image c s Y3 X3 ->
  tet_within sg lo hi Y0 Y1 Y2 Y3 -> tet_within sg lo hi X0 X1 X2 X3.
Proof.
  intros Hs H0 H1 H2 H3 [HT HD].
  assert (E : orientation X0 X1 X2 X3 = s ^ 3 * orientation Y0 Y1 Y2 Y3).
  { unfold orientation; rewrite (similar_vsub _ _ _ _ _ _ H0 H1), (similar_vsub _ _ _ _ _ _ H0 H2),
      (similar_vsub _ _ _ _ _ _ H0 H3); unfold dot, cross, spt; simpl; ring. }
  split; [rewrite E; assert (0 < s ^ 3) by (apply pow_lt; lra); nra |].
  rewrite (dihedral_similar c s Y0 Y1 Y2 Y3 X0 X1 X2 X3),
    (dihedral_similar c s Y0 Y2 Y1 Y3 X0 X2 X1 X3),
    (dihedral_similar c s Y0 Y3 Y1 Y2 X0 X3 X1 X2),
    (dihedral_similar c s Y1 Y2 Y0 Y3 X1 X2 X0 X3),
    (dihedral_similar c s Y1 Y3 Y0 Y2 X1 X3 X0 X2),
    (dihedral_similar c s Y2 Y3 Y0 Y1 X2 X3 X0 X1) by assumption.
  exact HD.
Qed.

Definition sc (d : R) (p : point) : point := Pt (d * px p) (d * py p) (d * pz p).

Lemma dot_sc d a b : dot (sc d a) (sc d b) = d * d * dot a b.
Proof. unfold dot, sc; simpl; ring. Qed.

Lemma isometry_orientation g d Y0 Y1 Y2 Y3 : isometry g d ->
  orientation (g Y0) (g Y1) (g Y2) (g Y3) = d * orientation Y0 Y1 Y2 Y3.
Proof.
  intros [_ [L [D C]]]; unfold orientation; rewrite <- !L, C.
  change (Pt (d * px (g (cross (vsub Y2 Y0) (vsub Y3 Y0))))
             (d * py (g (cross (vsub Y2 Y0) (vsub Y3 Y0))))
             (d * pz (g (cross (vsub Y2 Y0) (vsub Y3 Y0)))))
    with (sc d (g (cross (vsub Y2 Y0) (vsub Y3 Y0)))).
  transitivity (d * dot (g (vsub Y1 Y0)) (g (cross (vsub Y2 Y0) (vsub Y3 Y0))));
    [unfold dot, sc; simpl; ring | rewrite D; reflexivity].
Qed.

Lemma isometry_dihedral g d Yi Yj Yk Yl : isometry g d ->
  dihedral (g Yi) (g Yj) (g Yk) (g Yl) = dihedral Yi Yj Yk Yl.
Proof.
  intros Hg; pose proof Hg as [Hd [L [D C]]]; unfold dihedral, norm; rewrite <- !L, !C.
  set (n1 := cross (vsub Yj Yi) (vsub Yk Yi)); set (n2 := cross (vsub Yj Yi) (vsub Yl Yi)).
  change (Pt (d * px (g n1)) (d * py (g n1)) (d * pz (g n1))) with (sc d (g n1)).
  change (Pt (d * px (g n2)) (d * py (g n2)) (d * pz (g n2))) with (sc d (g n2)).
  assert (dd : d * d = 1) by (destruct Hd; subst; ring).
  rewrite !dot_sc, dd, !Rmult_1_l, !D; reflexivity.
Qed.

Lemma tet_within_isometry sg lo hi g d Y0 Y1 Y2 Y3 : isometry g d ->
  tet_within sg lo hi Y0 Y1 Y2 Y3 ->
  tet_within (if Rle_dec 0 d then sg else (- sg)%Z) lo hi (g Y0) (g Y1) (g Y2) (g Y3).
Proof.
  intros Hg [HT HD]; split.
  - rewrite (isometry_orientation g d) by exact Hg.
    destruct Hg as [[-> | ->] _]; destruct (Rle_dec 0 _); try lra.
    all: rewrite ?opp_IZR; try lra.
  - rewrite !(isometry_dihedral g d) by exact Hg; exact HD.
Qed.

(** Every tetrahedron of [Out] is in the bounds (strictly oriented, of the family's sign
    or, under a reflection, the opposite), when the families hold and the list is
    complete for [Out] (the premise, established by the Python checkers). *)
Theorem complete_within frac lo hi fams (Out : point -> point -> point -> point -> Prop) :
  (forall f, In f fams -> family_holds frac lo hi f) -> complete frac fams Out ->
  forall X0 X1 X2 X3, Out X0 X1 X2 X3 ->
  exists f sg, In f fams /\ (sg = sign f \/ sg = (- sign f)%Z) /\
               tet_within sg lo hi X0 X1 X2 X3.
Proof.
  intros Hf Hc X0 X1 X2 X3 HO.
  destruct (Hc _ _ _ _ HO) as [f [g [d [c [s [Y0 [Y1 [Y2 [Y3
    [Hin [Hg [Hs [P0 [P1 [P2 [P3 [S0 [S1 [S2 S3]]]]]]]]]]]]]]]]]]].
  exists f, (if Rle_dec 0 d then sign f else (- sign f)%Z); split; [exact Hin |]; split.
  - destruct (Rle_dec 0 d); [left | right]; reflexivity.
  - apply (tet_within_similar _ _ _ c s (g Y0) (g Y1) (g Y2) (g Y3)); try assumption.
    apply tet_within_isometry; [exact Hg |]; apply (Hf f Hin); assumption.
Qed.

(** The statement of a certificate's theorem. *)
Definition cert_statement (frac : zpt -> zpt -> Q) (lo hi : Q) (fams : list family) : Prop :=
  (forall f, In f fams -> family_holds frac (Q2R lo) (Q2R hi) f) /\
  forall Out : point -> point -> point -> point -> Prop, complete frac fams Out ->
    forall X0 X1 X2 X3, Out X0 X1 X2 X3 ->
    exists f sg, In f fams /\ (sg = sign f \/ sg = (- sign f)%Z) /\
                 tet_within sg (Q2R lo) (Q2R hi) X0 X1 X2 X3.

Theorem check_cert_statement frac lo hi tl tu data :
  check_cert frac lo hi tl tu data = true -> cert_statement frac lo hi (map fst data).
Proof.
  intros H; pose proof (check_cert_sound _ _ _ _ _ _ H) as F; split; [exact F |].
  intros Out Hc; apply (complete_within frac _ _ (map fst data) Out F Hc).
Qed.
