(** * The polynomial forms of a tetrahedron with vertices affine in their parameters.

    Vertex [k] runs from the integer point [A] ([u_k = 0]) to [B] ([u_k = 1]); in the
    homogeneous pair [(a_k, b_k) = (1 - u_k, u_k)] (variables [2k+1] and [2k+2]) its
    weighted position is [A a_k + B b_k] and its weight [a_k + b_k] (a fixed vertex:
    [A] and [1]).  The forms of [certificates/check_tet.py] are built from them:
    [T = P3 . n - w3 det(P0, P1, P2)] with [n = w2 P0 x P1 + w0 P1 x P2 + w1 P2 x P0],
    normals [wk Pi x Pj + wi Pj x Pk + wj Pk x Pi], edges [wi Pj - wj Pi].  Each is shown
    to evaluate, with every weight [1], to the geometric quantity ([tform_ev],
    [nform_ev], [eform_ev]). *)

From Coq Require Import Reals ZArith List Lra.
From GradedMesh3 Require Import Spec3 Poly3.
Import ListNotations.
Open Scope R_scope.

Definition pv := (pol * pol * pol)%type.
Definition ev_v (l : list R) (u : pv) : point :=
  match u with (x, y, z) => Pt (ev l x) (ev l y) (ev l z) end.

Definition vaddP (u v : pv) : pv :=
  match u, v with (a, b, c), (d, e, f) => (padd a d, padd b e, padd c f) end.
Definition vsubP (u v : pv) : pv :=
  match u, v with (a, b, c), (d, e, f) => (psub a d, psub b e, psub c f) end.
Definition scaleP (w : pol) (u : pv) : pv :=
  match u with (a, b, c) => (pmul w a, pmul w b, pmul w c) end.
Definition crossP (u v : pv) : pv :=
  match u, v with
  | (a1, a2, a3), (b1, b2, b3) =>
      (psub (pmul a2 b3) (pmul a3 b2), psub (pmul a3 b1) (pmul a1 b3),
       psub (pmul a1 b2) (pmul a2 b1))
  end.
Definition dotP (u v : pv) : pol :=
  match u, v with (a1, a2, a3), (b1, b2, b3) =>
    padd (padd (pmul a1 b1) (pmul a2 b2)) (pmul a3 b3) end.

Definition vadd (a b : point) : point := Pt (px a + px b) (py a + py b) (pz a + pz b).
Definition vscale (s : R) (a : point) : point := Pt (s * px a) (s * py a) (s * pz a).

Lemma ev_vaddP l u v : ev_v l (vaddP u v) = vadd (ev_v l u) (ev_v l v).
Proof. destruct u as [[a b] c], v as [[d e] f]; unfold vaddP, ev_v, vadd; simpl; rewrite !ev_add; reflexivity. Qed.
Lemma ev_vsubP l u v : ev_v l (vsubP u v) = vsub (ev_v l u) (ev_v l v).
Proof. destruct u as [[a b] c], v as [[d e] f]; unfold vsubP, ev_v, vsub; simpl; rewrite !ev_sub; reflexivity. Qed.
Lemma ev_scaleP l w u : ev_v l (scaleP w u) = vscale (ev l w) (ev_v l u).
Proof. destruct u as [[a b] c]; unfold scaleP, ev_v, vscale; simpl; rewrite !ev_mul; reflexivity. Qed.
Lemma ev_crossP l u v : ev_v l (crossP u v) = cross (ev_v l u) (ev_v l v).
Proof.
  destruct u as [[a b] c], v as [[d e] f]; unfold crossP, ev_v, cross; simpl;
    rewrite !ev_sub, !ev_mul; reflexivity.
Qed.
Lemma ev_dotP l u v : ev l (dotP u v) = dot (ev_v l u) (ev_v l v).
Proof.
  destruct u as [[a b] c], v as [[d e] f]; unfold dotP, ev_v, dot; simpl;
    rewrite !ev_add, !ev_mul; reflexivity.
Qed.

(** ** Vertices *)

Definition zeqb (a b : zpt) : bool :=
  match a, b with (x, y, z), (x', y', z') => (x =? x')%Z && (y =? y')%Z && (z =? z')%Z end.

Lemma zeqb_eq a b : zeqb a b = true -> a = b.
Proof.
  destruct a as [[x y] z], b as [[x' y'] z']; unfold zeqb.
  rewrite !Bool.andb_true_iff, !Z.eqb_eq; intros [[-> ->] ->]; reflexivity.
Qed.

Definition apos (k : nat) : positive := Pos.of_succ_nat (2 * k).
Definition bpos (k : nat) : positive := Pos.of_succ_nat (2 * k + 1).

Definition vform (k : nat) (A B : zpt) : pv * pol :=
  if zeqb A B then (match A with (x, y, z) => (pc x, pc y, pc z) end, pc 1)
  else
    let a := pX (apos k) in let b := pX (bpos k) in
    match A, B with
    | (x, y, z), (x', y', z') =>
        ((padd (pmul (pc x) a) (pmul (pc x') b), padd (pmul (pc y) a) (pmul (pc y') b),
          padd (pmul (pc z) a) (pmul (pc z') b)), padd a b)
    end.

Lemma vform_ev k A B l v :
  BinList.nth 0 (apos k) l = 1 - v -> BinList.nth 0 (bpos k) l = v ->
  ev_v l (fst (vform k A B)) = lerp (of_z A) (of_z B) v /\ ev l (snd (vform k A B)) = 1.
Proof.
  intros Ha Hb; unfold vform; destruct (zeqb A B) eqn:E.
  - apply zeqb_eq in E; subst B; destruct A as [[x y] z]; simpl.
    unfold ev_v, lerp, of_z; simpl; rewrite ?ev_c; split; [f_equal; ring | reflexivity].
  - destruct A as [[x y] z], B as [[x' y'] z']; simpl.
    unfold ev_v, lerp, of_z; simpl; rewrite ?ev_add, ?ev_mul, ?ev_c, ?ev_X, ?Ha, ?Hb.
    split; [f_equal; ring | ring].
Qed.

(** ** The forms of a tetrahedron *)

Definition four (A : Type) := (A * A * A * A)%type.
Definition pick {A : Type} (h : four A) (n : nat) : A :=
  match h with (a, b, c, d) => match n with O => a | 1%nat => b | 2%nat => c | _ => d end end.

Definition tform (h : four (pv * pol)) : pol :=
  let (p0, w0) := pick h 0 in let (p1, w1) := pick h 1 in
  let (p2, w2) := pick h 2 in let (p3, w3) := pick h 3 in
  let n := vaddP (vaddP (scaleP w2 (crossP p0 p1)) (scaleP w0 (crossP p1 p2)))
                 (scaleP w1 (crossP p2 p0)) in
  psub (dotP p3 n) (pmul w3 (dotP p0 (crossP p1 p2))).

Definition nform (h : four (pv * pol)) (i j k : nat) : pv :=
  let (pi, wi) := pick h i in let (pj, wj) := pick h j in let (pk, wk) := pick h k in
  vaddP (vaddP (scaleP wk (crossP pi pj)) (scaleP wi (crossP pj pk))) (scaleP wj (crossP pk pi)).

Definition eform (h : four (pv * pol)) (i j : nat) : pv :=
  let (pi, wi) := pick h i in let (pj, wj) := pick h j in vsubP (scaleP wi pj) (scaleP wj pi).

Definition wprod (h : four (pv * pol)) : pol :=
  pmul (pmul (pmul (snd (pick h 0)) (snd (pick h 1))) (snd (pick h 2))) (snd (pick h 3)).

(** [h] evaluates to the points [Y] with every weight [1]. *)
Definition evaluates (l : list R) (h : four (pv * pol)) (Y : four point) : Prop :=
  forall n, ev_v l (fst (pick h n)) = pick Y n /\ ev l (snd (pick h n)) = 1.

Ltac ev_rw := repeat (rewrite ?ev_sub, ?ev_add, ?ev_mul, ?ev_dotP, ?ev_vaddP, ?ev_vsubP,
                              ?ev_scaleP, ?ev_crossP).

Lemma tform_ev l h Y : evaluates l h Y ->
  ev l (tform h) = orientation (pick Y 0) (pick Y 1) (pick Y 2) (pick Y 3).
Proof.
  intros H; unfold tform.
  destruct (H 0%nat) as [P0 W0], (H 1%nat) as [P1 W1], (H 2%nat) as [P2 W2], (H 3%nat) as [P3 W3].
  destruct (pick h 0) as [p0 w0], (pick h 1) as [p1 w1], (pick h 2) as [p2 w2],
    (pick h 3) as [p3 w3]; simpl in *.
  ev_rw; rewrite P0, P1, P2, P3, W0, W1, W2, W3.
  destruct (pick Y 0), (pick Y 1), (pick Y 2), (pick Y 3).
  unfold orientation, dot, cross, vsub, vadd, vscale; simpl; ring.
Qed.

Lemma nform_ev l h Y i j k : evaluates l h Y ->
  ev_v l (nform h i j k) = cross (vsub (pick Y j) (pick Y i)) (vsub (pick Y k) (pick Y i)).
Proof.
  intros H; unfold nform.
  destruct (H i) as [Pi Wi], (H j) as [Pj Wj], (H k) as [Pk Wk].
  destruct (pick h i) as [pi wi], (pick h j) as [pj wj], (pick h k) as [pk wk]; simpl in *.
  ev_rw; rewrite Pi, Pj, Pk, Wi, Wj, Wk.
  destruct (pick Y i), (pick Y j), (pick Y k).
  unfold dot, cross, vsub, vadd, vscale; simpl; f_equal; ring.
Qed.

Lemma eform_ev l h Y i j : evaluates l h Y ->
  ev_v l (eform h i j) = vsub (pick Y j) (pick Y i).
Proof.
  intros H; unfold eform.
  destruct (H i) as [Pi Wi], (H j) as [Pj Wj].
  destruct (pick h i) as [pi wi], (pick h j) as [pj wj]; simpl in *.
  ev_rw; rewrite Pi, Pj, Wi, Wj.
  destruct (pick Y i), (pick Y j); unfold vsub, vscale; simpl; f_equal; ring.
Qed.

Lemma wprod_ev l h Y : evaluates l h Y -> ev l (wprod h) = 1.
Proof.
  intros H; unfold wprod; rewrite !ev_mul.
  rewrite (proj2 (H 0%nat)), (proj2 (H 1%nat)), (proj2 (H 2%nat)), (proj2 (H 3%nat)); ring.
Qed.

(** ** The forms of four segments, and their environment *)

Definition forms (E : four (zpt * zpt)) : four (pv * pol) :=
  match E with
  | (e0, e1, e2, e3) =>
      (vform 0 (fst e0) (snd e0), vform 1 (fst e1) (snd e1),
       vform 2 (fst e2) (snd e2), vform 3 (fst e3) (snd e3))
  end.

Definition env (v : four R) : list R :=
  match v with (v0, v1, v2, v3) => [1 - v0; v0; 1 - v1; v1; 1 - v2; v2; 1 - v3; v3]%list end.

Definition unit4 (v : four R) : Prop := forall n, 0 <= pick v n <= 1.

Definition points (E : four (zpt * zpt)) (v : four R) : four point :=
  match E, v with
  | (e0, e1, e2, e3), (v0, v1, v2, v3) =>
      (lerp (of_z (fst e0)) (of_z (snd e0)) v0, lerp (of_z (fst e1)) (of_z (snd e1)) v1,
       lerp (of_z (fst e2)) (of_z (snd e2)) v2, lerp (of_z (fst e3)) (of_z (snd e3)) v3)
  end.

Lemma env_ok_unit v : unit4 v -> env_ok (env v).
Proof.
  destruct v as [[[v0 v1] v2] v3]; intros H.
  pose proof (H 0%nat); pose proof (H 1%nat); pose proof (H 2%nat); pose proof (H 3%nat).
  simpl in *; unfold env_ok; repeat (constructor; [lra |]); constructor.
Qed.

Lemma forms_evaluate E v : evaluates (env v) (forms E) (points E v).
Proof.
  destruct E as [[[e0 e1] e2] e3], v as [[[v0 v1] v2] v3].
  intros [| [| [| n]]]; simpl; apply vform_ev; reflexivity.
Qed.
