(** * Polynomials with integer coefficients, evaluated in the reals, and the sign test.

    The polynomials are Coq's own normal forms ([Ring_polynom.Pol Z], those the [ring]
    tactic computes with); their sum, difference and product are [Ring_polynom]'s, proven
    to evaluate to the sum, difference and product ([Padd_ok], [Pmul_ok], [Psub_ok]).  The
    one inference of the checker is [pnonneg_ok]: when every variable is [>= 0] and every
    coefficient is [>= 0], the value is [>= 0] (each monomial is a product of
    non-negative numbers). *)

From Coq Require Import Reals ZArith List Ring_polynom Lra.
Import ListNotations.
Open Scope R_scope.

Definition pol := Pol Z.

Definition ARth := Rth_ARth (Eqsth R) (Eq_ext Rplus Rmult Ropp) RTheory.

Definition ev (l : list R) (p : pol) : R := Pphi 0 Rplus Rmult IZR l p.
Definition padd (p q : pol) : pol := Padd 0%Z Z.add Zeq_bool p q.
Definition pmul (p q : pol) : pol := Pmul 0%Z 1%Z Z.add Z.mul Zeq_bool p q.
Definition psub (p q : pol) : pol := Psub 0%Z Z.add Z.sub Z.opp Zeq_bool p q.
Definition popp (p : pol) : pol := Popp Z.opp p.
Definition pc (c : Z) : pol := Pc c.
Definition pX (j : positive) : pol := mk_X 0%Z 1%Z j.

Lemma ev_add l p q : ev l (padd p q) = ev l p + ev l q.
Proof. exact (Padd_ok (Eqsth R) (Eq_ext _ _ _) ARth R_rm q p l). Qed.

Lemma ev_mul l p q : ev l (pmul p q) = ev l p * ev l q.
Proof. exact (Pmul_ok (Eqsth R) (Eq_ext _ _ _) ARth R_rm p q l). Qed.

Lemma ev_sub l p q : ev l (psub p q) = ev l p - ev l q.
Proof. exact (Psub_ok (Eqsth R) (Eq_ext _ _ _) ARth R_rm q p l). Qed.

Lemma ev_opp l p : ev l (popp p) = - ev l p.
Proof. exact (Popp_ok (Eqsth R) (Eq_ext _ _ _) ARth R_rm p l). Qed.

Lemma ev_c l c : ev l (pc c) = IZR c.
Proof. reflexivity. Qed.

Lemma ev_X l j : ev l (pX j) = BinList.nth 0 j l.
Proof. symmetry; exact (mkX_ok (Eqsth R) (Eq_ext _ _ _) ARth R_rm j l). Qed.

(** ** The sign test *)

Fixpoint pnonneg (p : pol) : bool :=
  match p with
  | Pc c => Z.leb 0 c
  | Pinj _ q => pnonneg q
  | PX p _ q => pnonneg p && pnonneg q
  end.

Definition env_ok (l : list R) : Prop := Forall (Rle 0) l.

Lemma env_ok_tl l : env_ok l -> env_ok (tl l).
Proof. intros H; destruct H; simpl; [constructor | assumption]. Qed.

Lemma env_ok_jump j : forall l, env_ok l -> env_ok (BinList.jump j l).
Proof. induction j; intros l H; simpl; auto using env_ok_tl. Qed.

Lemma env_ok_hd l : env_ok l -> 0 <= hd 0 l.
Proof. intros H; destruct H; simpl; lra. Qed.

Lemma pow_pos_nonneg x i : 0 <= x -> 0 <= pow_pos Rmult x i.
Proof.
  intros Hx; induction i; simpl;
    repeat apply Rmult_le_pos; assumption.
Qed.

Lemma pnonneg_ok p : forall l, env_ok l -> pnonneg p = true -> 0 <= ev l p.
Proof.
  unfold ev; induction p as [c | j q IH | p IHp i q IHq]; intros l Hl H; simpl in *.
  - apply IZR_le, Z.leb_le, H.
  - apply IH; [apply env_ok_jump |]; assumption.
  - apply andb_prop in H; destruct H as [Hp Hq].
    apply Rplus_le_le_0_compat.
    + apply Rmult_le_pos; [apply IHp; assumption |].
      apply pow_pos_nonneg, env_ok_hd, Hl.
    + apply IHq; [apply env_ok_tl |]; assumption.
Qed.
