(** * Dihedral angles from the signs of polynomials.

    For the dihedral angle at edge [ij] (others [k], [l]) with [e = Pj - Pi],
    [n1 = e x (Pk - Pi)], [n2 = e x (Pl - Pi)], [D = n1 . n2]: Lagrange's identity gives
    [|n1|^2 |n2|^2 = D^2 + T^2 |e|^2] ([T] the orientation determinant), so for [t > 0]:
    [D <= 0] or [t^2 D^2 <= T^2 |e|^2] gives a dihedral [>= atan t], and [D >= 0] or the
    same inequality gives a dihedral [<= 180 deg - atan t] ([dihedral_lo],
    [dihedral_up]). *)

From Coq Require Import Reals QArith Qreals ZArith Lra Psatz.
From GradedMesh3 Require Import Spec3.
Open Scope R_scope.

Lemma atan_le x y : x <= y -> atan x <= atan y.
Proof. intros [H | H]; [left; apply atan_increasing; exact H | subst; lra]. Qed.

Lemma sqr_lt_1 c : c * c < 1 -> 0 < 1 - c².
Proof. unfold Rsqr; lra. Qed.

Lemma acos_half_le c : -1 < c <= 0 -> PI / 2 <= acos c.
Proof.
  intros [H1 H2]; unfold acos.
  destruct (Rle_dec c (-1)); [lra |]; destruct (Rle_dec 1 c); [lra |].
  assert (Hs : 0 < sqrt (1 - c²)) by (apply sqrt_lt_R0; unfold Rsqr; nra).
  assert (atan (c / sqrt (1 - c²)) <= 0); [| lra].
  rewrite <- atan_0; apply atan_le; unfold Rdiv.
  assert (0 < / sqrt (1 - c²)) by (apply Rinv_0_lt_compat; lra); nra.
Qed.

Lemma acos_le_half c : 0 <= c < 1 -> acos c <= PI / 2.
Proof.
  intros [H1 H2]; unfold acos.
  destruct (Rle_dec c (-1)); [lra |]; destruct (Rle_dec 1 c); [lra |].
  assert (Hs : 0 < sqrt (1 - c²)) by (apply sqrt_lt_R0; unfold Rsqr; nra).
  assert (0 <= atan (c / sqrt (1 - c²))); [| lra].
  rewrite <- atan_0; apply atan_le; unfold Rdiv.
  assert (0 < / sqrt (1 - c²)) by (apply Rinv_0_lt_compat; lra); nra.
Qed.

Lemma acos_lo D N X t :
  0 < X -> 0 < N -> N * N = D * D + X -> 0 < t -> (D <= 0 \/ t * t * (D * D) <= X) ->
  atan t <= acos (D / N).
Proof.
  intros HX HN HNN Ht HD.
  assert (Hc : D / N * (D / N) < 1).
  { replace (D / N * (D / N)) with (D * D / (N * N)) by (field; lra).
    rewrite HNN; apply (Rmult_lt_reg_r (D * D + X)); [nra |].
    unfold Rdiv; rewrite Rmult_assoc, Rinv_l by nra; nra. }
  pose proof (atan_bound t) as [_ Hat].
  destruct (Rle_dec D 0) as [Hn | Hp].
  - assert (-1 < D / N <= 0).
    { split; [nra |]. unfold Rdiv; assert (0 < / N) by (apply Rinv_0_lt_compat; lra); nra. }
    pose proof (acos_half_le _ H); lra.
  - apply Rnot_le_lt in Hp.
    destruct HD as [HD | HD]; [lra |].
    assert (Hc0 : 0 < D / N) by (apply Rdiv_lt_0_compat; lra).
    rewrite (acos_atan _ Hc0); apply atan_le.
    assert (H1 : 0 < 1 - (D / N)²) by (apply sqr_lt_1; exact Hc).
    set (s := sqrt (1 - (D / N)²) / (D / N)).
    assert (Hs0 : 0 < s) by (apply Rdiv_lt_0_compat; [apply sqrt_lt_R0 |]; lra).
    assert (Hss : s * s = X / (D * D)).
    { unfold s; replace (sqrt (1 - (D / N)²) / (D / N) * (sqrt (1 - (D / N)²) / (D / N)))
        with ((sqrt (1 - (D / N)²) * sqrt (1 - (D / N)²)) / ((D / N) * (D / N)))
        by (field; lra).
      assert (E1 : 1 - (D / N)² = X / (N * N)).
      { replace X with (N * N - D * D) by lra; unfold Rsqr; field; lra. }
      rewrite sqrt_sqrt by lra; rewrite E1; field; split; lra. }
    assert (t * t <= s * s).
    { rewrite Hss; apply (Rmult_le_reg_r (D * D)); [nra |].
      replace (X / (D * D) * (D * D)) with X by (field; lra); lra. }
    nra.
Qed.

Lemma acos_up D N X t :
  0 < X -> 0 < N -> N * N = D * D + X -> 0 < t -> (0 <= D \/ t * t * (D * D) <= X) ->
  acos (D / N) <= PI - atan t.
Proof.
  intros HX HN HNN Ht HD.
  pose proof (atan_bound t) as [_ Hat].
  assert (Hc : D / N * (D / N) < 1).
  { replace (D / N * (D / N)) with (D * D / (N * N)) by (field; lra).
    rewrite HNN; apply (Rmult_lt_reg_r (D * D + X)); [nra |].
    unfold Rdiv; rewrite Rmult_assoc, Rinv_l by nra; nra. }
  destruct (Rle_dec 0 D) as [Hp | Hn].
  - assert (0 <= D / N < 1) by (split; [apply Rmult_le_pos; [lra | left; apply Rinv_0_lt_compat; lra] | nra]).
    pose proof (acos_le_half _ H); lra.
  - apply Rnot_le_lt in Hn.
    destruct HD as [HD | HD]; [lra |].
    assert (E : acos (D / N) = PI - acos (- D / N)).
    { replace (- D / N) with (- (D / N)) by (field; lra); rewrite acos_opp; ring. }
    rewrite E.
    assert (atan t <= acos (- D / N)); [| lra].
    apply (acos_lo (- D) N X t); try assumption; [lra | right; nra].
Qed.

(** ** Lagrange's identity and the dihedral angle *)

Lemma dot_nonneg a : 0 <= dot a a.
Proof. destruct a; unfold dot; simpl; nra. Qed.

Lemma lagrange e a b :
  dot (cross e a) (cross e a) * dot (cross e b) (cross e b) =
  dot (cross e a) (cross e b) * dot (cross e a) (cross e b) +
  dot e (cross a b) * dot e (cross a b) * dot e e.
Proof. destruct e, a, b; unfold dot, cross; simpl; ring. Qed.

Lemma dihedral_parts pi pj pk pl T :
  let e := vsub pj pi in
  let D := dot (cross e (vsub pk pi)) (cross e (vsub pl pi)) in
  dot e (cross (vsub pk pi) (vsub pl pi)) * dot e (cross (vsub pk pi) (vsub pl pi)) = T * T ->
  T <> 0 ->
  exists N, 0 < N /\ 0 < T * T * dot e e /\ N * N = D * D + T * T * dot e e /\
            dihedral pi pj pk pl = acos (D / N).
Proof.
  intros e D HT HT0.
  set (a := vsub pk pi); set (b := vsub pl pi); fold a b in HT.
  assert (HE : 0 < dot e e).
  { destruct (dot_nonneg e) as [H | H]; [exact H |].
    exfalso; apply HT0.
    assert (Hz : px e = 0 /\ py e = 0 /\ pz e = 0).
    { unfold dot in H; destruct e; simpl in *; repeat split; nra. }
    destruct Hz as [Hx [Hy Hz]].
    assert (T * T = 0) by (rewrite <- HT; unfold dot, cross; rewrite Hx, Hy, Hz; ring).
    nra. }
  assert (HX : 0 < T * T * dot e e) by (apply Rmult_lt_0_compat; [nra | exact HE]).
  exists (norm (cross e a) * norm (cross e b)); split; [| split; [exact HX | split]].
  - pose proof (lagrange e a b) as L; rewrite HT in L.
    assert (0 < dot (cross e a) (cross e a) * dot (cross e b) (cross e b)) as P.
    { rewrite L; fold D; nra. }
    pose proof (dot_nonneg (cross e a)); pose proof (dot_nonneg (cross e b)).
    unfold norm; apply Rmult_lt_0_compat; apply sqrt_lt_R0; nra.
  - unfold norm.
    replace (sqrt (dot (cross e a) (cross e a)) * sqrt (dot (cross e b) (cross e b)) *
             (sqrt (dot (cross e a) (cross e a)) * sqrt (dot (cross e b) (cross e b))))
      with ((sqrt (dot (cross e a) (cross e a)) * sqrt (dot (cross e a) (cross e a))) *
            (sqrt (dot (cross e b) (cross e b)) * sqrt (dot (cross e b) (cross e b)))) by ring.
    rewrite !sqrt_sqrt by apply dot_nonneg.
    rewrite lagrange, HT; reflexivity.
  - reflexivity.
Qed.

Lemma dihedral_lo pi pj pk pl T t :
  let e := vsub pj pi in
  let D := dot (cross e (vsub pk pi)) (cross e (vsub pl pi)) in
  dot e (cross (vsub pk pi) (vsub pl pi)) * dot e (cross (vsub pk pi) (vsub pl pi)) = T * T ->
  T <> 0 -> 0 < t -> (D <= 0 \/ t * t * (D * D) <= T * T * dot e e) ->
  atan t <= dihedral pi pj pk pl.
Proof.
  intros e D HT HT0 Ht HD.
  destruct (dihedral_parts pi pj pk pl T HT HT0) as [N [HN [HX [HNN E]]]].
  rewrite E; apply (acos_lo D N (T * T * dot e e)); assumption.
Qed.

Lemma dihedral_up pi pj pk pl T t :
  let e := vsub pj pi in
  let D := dot (cross e (vsub pk pi)) (cross e (vsub pl pi)) in
  dot e (cross (vsub pk pi) (vsub pl pi)) * dot e (cross (vsub pk pi) (vsub pl pi)) = T * T ->
  T <> 0 -> 0 < t -> (0 <= D \/ t * t * (D * D) <= T * T * dot e e) ->
  dihedral pi pj pk pl <= PI - atan t.
Proof.
  intros e D HT HT0 Ht HD.
  destruct (dihedral_parts pi pj pk pl T HT HT0) as [N [HN [HX [HNN E]]]].
  rewrite E; apply (acos_up D N (T * T * dot e e)); assumption.
Qed.
