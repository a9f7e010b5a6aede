(** * [tan theta <= t] to about 45 digits (the uniform 3D certificates state [t_low],
    [t_up] within about 1e-34 of the tangents).

    [Tangent.tan_check_gen_sound] with a finer [PI] bound ([pi_hi3], 41
    decimals, from Machin's formula with 2 * 24 terms), [x] rounded up to a multiple of
    [2^-160], and [taylor3_n] Taylor terms. *)

From Coq Require Import Reals QArith Qreals ZArith Lra Psatz Bool.
From Coq Require Import Reals.Machin.
From GradedMesh Require Import Tangent.
Open Scope R_scope.

Definition pi_hi3 : Q :=
  314159265358979323846264338327950288419717 # 100000000000000000000000000000000000000000.

Lemma PI_le_pi_hi3 : PI <= Q2R pi_hi3.
Proof. apply (PI_le_machin 24); vm_compute; reflexivity. Qed.

Definition taylor3_n : nat := 6.

Definition round_up3 (x : Q) : Q :=
  Qmake ((Qnum x * Zpos (2 ^ 160) + Zpos (Qden x) - 1) / Zpos (Qden x))%Z (2 ^ 160).

Definition tan_check3 (theta t : Q) : bool := tan_check_gen pi_hi3 round_up3 taylor3_n theta t.

Theorem tan_check3_sound theta t :
  tan_check3 theta t = true -> tan (Q2R theta * PI / 180) <= Q2R t.
Proof. apply tan_check_gen_sound, PI_le_pi_hi3. Qed.
