(** * [tan theta <= t] to about 45 digits (the uniform 3D certificates state [t_low],
    [t_up] within about 1e-34 of the tangents).

    The argument of [Tangent.tan_check_n_sound] with a finer [PI] bound ([pi_hi3], 41
    decimals, from Machin's formula with 2 * 24 terms), [x] rounded up to a multiple of
    [2^-160], and [taylor3_n] Taylor terms. *)

From Coq Require Import Reals QArith Qreals ZArith Lra Psatz Bool.
From Coq Require Import Reals.Machin.
From GradedMesh Require Import Tangent.
Open Scope R_scope.

Definition pi_hi3 : Q :=
  314159265358979323846264338327950288419717 # 100000000000000000000000000000000000000000.

Lemma PI_le_pi_hi3 : PI <= Q2R pi_hi3.
Proof.
  destruct (PI_2_3_7_ineq 24) as [_ H].
  rewrite <- (qsum_R qmachin _ _ qmachin_R) in H.
  assert (E : (4 * qsum qmachin (2 * 24) <= pi_hi3)%Q)
    by (apply Qle_bool_iff; vm_compute; reflexivity).
  apply Qle_Rle in E; rewrite Q2R_mult in E.
  replace (Q2R 4) with 4 in E by (unfold Q2R; simpl; field).
  lra.
Qed.

Definition taylor3_n : nat := 6.

Definition round_up3 (x : Q) : Q :=
  Qmake ((Qnum x * Zpos (2 ^ 160) + Zpos (Qden x) - 1) / Zpos (Qden x))%Z (2 ^ 160).

Definition tan_check3 (theta t : Q) : bool :=
  let x := round_up3 (theta * pi_hi3 / 180) in
  let S := qsum (qsin_term x) (2 * (taylor3_n + 1)) in
  let C := qsum (qcos_term x) (2 * taylor3_n + 1) in
  negb (Qle_bool theta 0) && Qle_bool (theta * pi_hi3 / 180) x && Qle_bool x (3 # 2)
  && negb (Qle_bool C 0) && Qle_bool S (t * C).

Theorem tan_check3_sound theta t :
  tan_check3 theta t = true -> tan (Q2R theta * PI / 180) <= Q2R t.
Proof.
  unfold tan_check3; set (n := taylor3_n); set (x := round_up3 (theta * pi_hi3 / 180)).
  rewrite !andb_true_iff; intros [[[[H0 Hup] Hx] HC] HS].
  apply qlt_true in H0; apply qle_true in Hup; apply qle_true in Hx; apply qlt_true in HC;
    apply qle_true in HS.
  rewrite Q2R_mult in HS.
  rewrite (qsum_R _ _ _ (qsin_term_R x)) in HS; rewrite (qsum_R _ _ _ (qcos_term_R x)) in HC, HS.
  fold (sin_approx (Q2R x) (2 * (n + 1))) in HS.
  fold (cos_approx (Q2R x) (2 * n + 1)) in HC, HS.
  replace (Q2R 0) with 0 in H0, HC by (unfold Q2R; simpl; field).
  replace (Q2R (3 # 2)) with (3 / 2) in Hx by (unfold Q2R; simpl; field).
  assert (Ex : Q2R theta * Q2R pi_hi3 / 180 <= Q2R x).
  { rewrite Q2R_div, Q2R_mult in Hup by (unfold Qeq; simpl; discriminate).
    replace (Q2R 180) with 180 in Hup by (unfold Q2R; simpl; field); exact Hup. }
  pose proof PI_le_pi_hi3 as Hpi; pose proof PI_RGT_0 as Hpi0; pose proof PI2_3_2 as Hpi2.
  set (y := Q2R theta * PI / 180).
  assert (Hy0 : 0 <= y) by (unfold y; apply Rmult_le_pos; [apply Rmult_le_pos |]; lra).
  assert (Hyx : y <= Q2R x).
  { assert (y <= Q2R theta * Q2R pi_hi3 / 180); [| lra].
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
  - assert (0 <= Q2R t) by (apply (Rmult_le_reg_r C); [lra | nra]).
    nra.
Qed.
