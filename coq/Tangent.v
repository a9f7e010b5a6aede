(** * [tan theta <= t] from the standard library alone.

    A certificate states a rational [t >= tan theta] (theta in degrees).  This file proves
    it by computation in exact rationals, with no library beyond Coq's [Reals]:
    - [PI <= pi_hi] (a 20-digit decimal), proven once here from Machin's formula in the
      standard library ([Machin.PI_2_3_7_ineq]: [PI / 4] is below every partial sum of
      [2 atan (1/3) + atan (1/7)] that ends on an even term);
    - so [y := theta PI / 180 <= x := theta pi_hi / 180], and [sin y <= sin x <= S],
      [cos y >= cos x >= C] with [S], [C] the standard library's alternating Taylor
      bounds ([Rtrigo1.sin_bound], [Rtrigo1.cos_bound]) evaluated at the rational [x];
    - [tan y = sin y / cos y <= S / C <= t] when [0 < C] and [S <= t C].
    The real sums of the standard library are computed by their exact rational
    counterparts ([qsum], [qpow], [pfact]), shown equal to them by induction. *)

From Coq Require Import Reals QArith Qreals ZArith Lra Psatz Bool.
From Coq Require Import Reals.Machin.

Open Scope R_scope.

(** ** Rational counterparts of the standard library's sums *)

Fixpoint qsum (f : nat -> Q) (n : nat) : Q :=
  match n with
  | O => f O
  | S m => Qred (qsum f m + f (S m))
  end.

Fixpoint qpow (x : Q) (n : nat) : Q :=
  match n with
  | O => 1%Q
  | S m => (x * qpow x m)%Q
  end.

(** [n!] as a [positive]. *)
Fixpoint pfact (n : nat) : positive :=
  match n with
  | O => 1%positive
  | S m => (Pos.of_succ_nat m * pfact m)%positive
  end.

Lemma Q2R_red q : Q2R (Qred q) = Q2R q.
Proof. apply Qeq_eqR, Qred_correct. Qed.

Lemma qsum_R (f : nat -> Q) (g : nat -> R) n :
  (forall i, Q2R (f i) = g i) -> Q2R (qsum f n) = sum_f_R0 g n.
Proof.
  intros E; induction n as [| n IH]; cbn [qsum sum_f_R0]; [apply E |].
  rewrite Q2R_red, Q2R_plus, IH, E; reflexivity.
Qed.

Lemma qpow_R x n : Q2R (qpow x n) = Q2R x ^ n.
Proof.
  induction n as [| n IH]; simpl.
  - unfold Q2R; simpl; field.
  - rewrite Q2R_mult, IH; reflexivity.
Qed.

Lemma pos_succ_R n : IZR (Zpos (Pos.of_succ_nat n)) = INR (S n).
Proof. rewrite Zpos_P_of_succ_nat, <- Nat2Z.inj_succ, <- INR_IZR_INZ; reflexivity. Qed.

Lemma pfact_R n : IZR (Zpos (pfact n)) = INR (fact n).
Proof.
  induction n as [| n IH]; [reflexivity |].
  cbn [pfact fact]; rewrite Pos2Z.inj_mul, mult_IZR, pos_succ_R, IH, <- mult_INR.
  reflexivity.
Qed.

Lemma Q2R_inv_pos p : Q2R (1 # p) = / IZR (Zpos p).
Proof. unfold Q2R; simpl; field; apply IZR_neq; discriminate. Qed.

Definition qalt (i : nat) : Q := qpow (-1) i.

Lemma qalt_R i : Q2R (qalt i) = (-1) ^ i.
Proof.
  unfold qalt; rewrite qpow_R; f_equal; unfold Q2R; simpl; field.
Qed.

(** ** [PI <= pi_hi] *)

Definition pi_hi : Q := 31415926535897932385 # 10000000000000000000.

Definition qratan (x : Q) (n : nat) : Q :=
  (qpow x (2 * n + 1) * (1 # Pos.of_succ_nat (2 * n)))%Q.

Lemma qratan_R x n : Q2R (qratan x n) = Ratan_seq (Q2R x) n.
Proof.
  unfold qratan, Ratan_seq; rewrite Q2R_mult, qpow_R, Q2R_inv_pos, pos_succ_R.
  replace (S (2 * n)) with (2 * n + 1)%nat by lia; reflexivity.
Qed.

Definition qmachin (i : nat) : Q :=
  (qalt i * (2 * qratan (1 # 3) i + qratan (1 # 7) i))%Q.

Lemma qmachin_R i : Q2R (qmachin i) = tg_alt PI_2_3_7_tg i.
Proof.
  unfold qmachin, tg_alt, PI_2_3_7_tg.
  rewrite Q2R_mult, qalt_R, Q2R_plus, Q2R_mult, !qratan_R.
  replace (Q2R 2) with 2 by (unfold Q2R; simpl; field).
  replace (Q2R (1 # 3)) with (/ 3) by (unfold Q2R; simpl; field).
  replace (Q2R (1 # 7)) with (/ 7) by (unfold Q2R; simpl; field).
  reflexivity.
Qed.

(** Any rational above [4] times Machin's sum of [2 n] terms bounds [PI] from above. *)
Lemma PI_le_machin n q : Qle_bool (4 * qsum qmachin (2 * n)) q = true -> PI <= Q2R q.
Proof.
  intro E; apply Qle_bool_iff, Qle_Rle in E.
  destruct (PI_2_3_7_ineq n) as [_ H].
  rewrite <- (qsum_R qmachin _ _ qmachin_R) in H.
  rewrite Q2R_mult in E.
  replace (Q2R 4) with 4 in E by (unfold Q2R; simpl; field).
  lra.
Qed.

Lemma PI_le_pi_hi : PI <= Q2R pi_hi.
Proof. apply (PI_le_machin 15); vm_compute; reflexivity. Qed.

(** ** The Taylor bounds at a rational *)

Definition qsin_term (x : Q) (i : nat) : Q :=
  (qalt i * (qpow x (2 * i + 1) * (1 # pfact (2 * i + 1))))%Q.

Definition qcos_term (x : Q) (i : nat) : Q :=
  (qalt i * (qpow x (2 * i) * (1 # pfact (2 * i))))%Q.

Lemma qsin_term_R x i : Q2R (qsin_term x i) = sin_term (Q2R x) i.
Proof.
  unfold qsin_term, sin_term; rewrite !Q2R_mult, qalt_R, qpow_R, Q2R_inv_pos, pfact_R.
  reflexivity.
Qed.

Lemma qcos_term_R x i : Q2R (qcos_term x i) = cos_term (Q2R x) i.
Proof.
  unfold qcos_term, cos_term; rewrite !Q2R_mult, qalt_R, qpow_R, Q2R_inv_pos, pfact_R.
  reflexivity.
Qed.

(** The number of terms: [sin_approx x 6] (above [sin x]) and [cos_approx x 5] (below
    [cos x]), i.e. [n = 2] in [sin_bound] and [cos_bound]: for the certificates' angles
    (x about 0.1) the omitted terms are below 1e-20. *)
Definition taylor_n : nat := 2.

(** [x] rounded up to a multiple of [2^-64] (its exactness is not needed: [tan_check]
    tests that the result is above [x]); it keeps the numbers of the sums small. *)
Definition round_up (x : Q) : Q :=
  Qmake ((Qnum x * Zpos (2 ^ 64) + Zpos (Qden x) - 1) / Zpos (Qden x))%Z (2 ^ 64).

(** The check: [0 < theta], [theta pi_q / 180 <= x <= 3/2 < PI / 2], [0 < C] and
    [S <= t C], with [S] and [C] the Taylor bounds at [x], for any rational [pi_q >= PI]
    and any rounding [round] (its result is tested to be above [theta pi_q / 180]). *)
Definition tan_check_gen (pi_q : Q) (round : Q -> Q) (n : nat) (theta t : Q) : bool :=
  let x := round (theta * pi_q / 180)%Q in
  let S := qsum (qsin_term x) (2 * (n + 1)) in
  let C := qsum (qcos_term x) (2 * n + 1) in
  negb (Qle_bool theta 0) && Qle_bool (theta * pi_q / 180) x && Qle_bool x (3 # 2)
  && negb (Qle_bool C 0) && Qle_bool S (t * C).

(** The check with [pi_hi] and [round_up]. *)
Definition tan_check_n (n : nat) (theta t : Q) : bool := tan_check_gen pi_hi round_up n theta t.

Lemma qlt_true a b : negb (Qle_bool b a) = true -> Q2R a < Q2R b.
Proof.
  rewrite negb_true_iff; intro H; apply Qlt_Rlt, Qnot_le_lt.
  rewrite <- Qle_bool_iff; congruence.
Qed.

Lemma qle_true a b : Qle_bool a b = true -> Q2R a <= Q2R b.
Proof. intro H; apply Qle_Rle, Qle_bool_iff, H. Qed.

Theorem tan_check_gen_sound pi_q round n theta t :
  PI <= Q2R pi_q -> tan_check_gen pi_q round n theta t = true ->
  tan (Q2R theta * PI / 180) <= Q2R t.
Proof.
  intro Hpi; unfold tan_check_gen; set (x := round (theta * pi_q / 180)%Q).
  rewrite !andb_true_iff; intros [[[[H0 Hup] Hx] HC] HS].
  apply qlt_true in H0; apply qle_true in Hup; apply qle_true in Hx; apply qlt_true in HC;
    apply qle_true in HS.
  rewrite Q2R_mult in HS.
  rewrite (qsum_R _ _ _ (qsin_term_R x)) in HS; rewrite (qsum_R _ _ _ (qcos_term_R x)) in HC, HS.
  fold (sin_approx (Q2R x) (2 * (n + 1))) in HS.
  fold (cos_approx (Q2R x) (2 * n + 1)) in HC, HS.
  replace (Q2R 0) with 0 in H0, HC by (unfold Q2R; simpl; field).
  replace (Q2R (3 # 2)) with (3 / 2) in Hx by (unfold Q2R; simpl; field).
  assert (Ex : Q2R theta * Q2R pi_q / 180 <= Q2R x).
  { rewrite Q2R_div, Q2R_mult in Hup by (unfold Qeq; simpl; discriminate).
    replace (Q2R 180) with 180 in Hup by (unfold Q2R; simpl; field); exact Hup. }
  pose proof PI_RGT_0 as Hpi0; pose proof PI2_3_2 as Hpi2.
  set (y := Q2R theta * PI / 180).
  assert (Hy0 : 0 <= y) by (unfold y; apply Rmult_le_pos; [apply Rmult_le_pos |]; lra).
  assert (Hyx : y <= Q2R x).
  { assert (y <= Q2R theta * Q2R pi_q / 180); [| lra].
    unfold y, Rdiv; apply Rmult_le_compat_r; [lra |]; apply Rmult_le_compat_l; lra. }
  assert (Hx0 : 0 <= Q2R x) by lra.
  destruct (sin_bound (Q2R x) n Hx0 ltac:(lra)) as [_ Hs].
  destruct (cos_bound (Q2R x) n ltac:(lra) ltac:(lra)) as [Hc _].
  assert (Hsy : sin y <= sin (Q2R x)) by (apply sin_incr_1; lra).
  assert (Hcy : cos (Q2R x) <= cos y) by (apply cos_decr_1; lra).
  assert (Hs0 : 0 <= sin y) by (apply sin_ge_0; lra).
  set (S := sin_approx (Q2R x) (2 * (n + 1))) in *.
  set (C := cos_approx (Q2R x) (2 * n + 1)) in *.
  unfold tan; apply (Rmult_le_reg_r (cos y)); [lra |].
  unfold Rdiv; rewrite Rmult_assoc, Rinv_l by lra; rewrite Rmult_1_r.
  assert (S0 : 0 <= S) by lra.
  assert (Q2R t * C <= Q2R t * cos y \/ Q2R t * cos y < Q2R t * C) as [Ht | Ht] by lra.
  - lra.
  - (* then t < 0, impossible since S >= 0 and C > 0 force t >= 0 *)
    assert (0 <= Q2R t) by (apply (Rmult_le_reg_r C); [lra | nra]).
    nra.
Qed.

Theorem tan_check_n_sound n theta t :
  tan_check_n n theta t = true -> tan (Q2R theta * PI / 180) <= Q2R t.
Proof. apply tan_check_gen_sound, PI_le_pi_hi. Qed.

Definition tan_check (theta t : Q) : bool := tan_check_n taylor_n theta t.

Theorem tan_check_sound theta t :
  tan_check theta t = true -> tan (Q2R theta * PI / 180) <= Q2R t.
Proof. apply tan_check_n_sound. Qed.


(** ** [cot phi <= c] for the largest angle ([90 < phi < 180] degrees)

    With [c < 0]: [cot phi = - 1 / tan (180 - phi)], so [cot phi <= c] when
    [tan (180 - phi) <= - 1 / c], which [tan_check_n] shows (with [cot_n] terms: the
    certificates state [c] within about 1e-15 of [cot phi], and [180 - phi] is about
    24 degrees). *)

Definition cot_n : nat := 4.

Definition cot_check (phi c : Q) : bool :=
  negb (Qle_bool phi 90) && negb (Qle_bool 180 phi) && negb (Qle_bool 0 c)
  && tan_check_n cot_n (180 - phi) (- / c).

Theorem cot_check_sound phi c :
  cot_check phi c = true ->
  PI / 2 < Q2R phi * PI / 180 < PI /\
  cos (Q2R phi * PI / 180) <= Q2R c * sin (Q2R phi * PI / 180).
Proof.
  unfold cot_check; rewrite !andb_true_iff; intros [[[H90 H180] Hc] Ht].
  apply qlt_true in H90; apply qlt_true in H180; apply qlt_true in Hc.
  apply tan_check_n_sound in Ht.
  replace (Q2R 90) with 90 in H90 by (unfold Q2R; simpl; field).
  replace (Q2R 180) with 180 in H180 by (unfold Q2R; simpl; field).
  replace (Q2R 0) with 0 in Hc by (unfold Q2R; simpl; field).
  assert (Hc0 : Q2R c <> 0) by lra.
  assert (Ec : ~ (c == 0)%Q) by (intro E; apply Hc0; rewrite E; unfold Q2R; simpl; field).
  rewrite Q2R_minus, Q2R_opp, Q2R_inv in Ht by exact Ec.
  replace (Q2R 180) with 180 in Ht by (unfold Q2R; simpl; field).
  pose proof PI_RGT_0 as Hpi.
  set (phr := Q2R phi * PI / 180) in *.
  assert (Hph : PI / 2 < phr < PI).
  { unfold phr; assert (H1 : 0 < PI / 180) by lra.
    replace (Q2R phi * PI / 180) with (Q2R phi * (PI / 180)) by (unfold Rdiv; ring).
    split; nra. }
  split; [exact Hph |].
  replace ((180 - Q2R phi) * PI / 180) with (PI - phr) in Ht by (unfold phr; field).
  assert (Hs : 0 < sin phr) by (apply sin_gt_0; lra).
  assert (Hco : cos phr < 0) by (apply cos_lt_0; lra).
  assert (Ecos : cos (PI - phr) = - cos phr)
    by (rewrite cos_minus, cos_PI, sin_PI; ring).
  unfold tan in Ht; rewrite sin_PI_x, Ecos in Ht.
  (* sin / (- cos) <= - / c with - cos > 0 and - / c > 0 *)
  assert (Hd : sin phr <= - / Q2R c * - cos phr).
  { apply (Rmult_le_compat_r (- cos phr)) in Ht; [| lra].
    replace (sin phr / - cos phr * - cos phr) with (sin phr) in Ht by (field; lra); lra. }
  assert (E : - / Q2R c * - cos phr * Q2R c = cos phr) by (field; exact Hc0).
  assert (Q2R c * sin phr >= Q2R c * (- / Q2R c * - cos phr))
    by (apply Rle_ge, Rmult_le_compat_neg_l; lra).
  lra.
Qed.
