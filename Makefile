# Default target prints help. Every target creates and uses its own virtual environment.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip --disable-pip-version-check -q
STAMP  := $(VENV)/.installed
TSTAMP := $(VENV)/.installed-test
BSTAMP := $(VENV)/.installed-bench
FUZZ_EXAMPLES ?= 20000
# make test: pytest-xdist workers (auto: one per core); whole test files go to one worker, so
# a module's expensive fixtures (the Coq build, the committed certificates' checks) run once.
TEST_WORKERS ?= auto

.PHONY: help prove prove-3d prove-surface prove-all check check-3d check-all coq coq-3d coqchk coq-install test fuzz bench bench-fem bench-prove figures clean

help:
	@echo "make prove    regenerate the 8 certificates of the mesher's rule and REPORT.md, then check them"
	@echo "make prove-all  the same, and the 4 certificates of the paper-long-edge model variant"
	@echo "make prove-3d the 3D certificates (certificates/tet/), then their re-check"
	@echo "make prove-surface the surface-graded T(beta) certificates (certificates/tet/surface/), then their re-check"
	@echo "make check    re-verify the 8 committed certificates of the mesher's rule with the exact checker"
	@echo "make check-all  the same, and the 4 of the paper-long-edge model variant"
	@echo "make check-3d re-verify the committed 3D certificates (certificates/tet/, tet/surface/) with the exact 3D checkers"
	@echo "make coq      re-check the certificates in Coq (installs coq if missing)"
	@echo "make coq-3d   re-check the exact step of the 8.5 deg surface certificate and its uniform certificate in Coq (COQ3D=files)"
	@echo "make coqchk   the same, and re-check the compiled libraries with coqchk -o (COQCHK=certificate files)"
	@echo "make test     run the test suite (installs the test extras)"
	@echo "make fuzz     long Hypothesis run (FUZZ_EXAMPLES=$(FUZZ_EXAMPLES))"
	@echo "make bench    mesher benchmark against Triangle"
	@echo "make bench-fem  P1 degrees of freedom at equal H1 error: this mesher, Triangle, gmsh"
	@echo "make bench-prove  median time of each phase of make prove over 3 runs"
	@echo "make figures  regenerate the figures in docs/figures"
	@echo "make clean    remove the virtual environment and caches"

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PIP) install -c constraints.txt -e .
	@touch $@

$(TSTAMP): $(STAMP)
	$(PIP) install -c constraints.txt -e ".[test]"
	@touch $@

$(BSTAMP): $(STAMP)
	$(PIP) install -c constraints.txt -e ".[bench]"
	@touch $@

# The checker runs as two processes, one per balance mode, each checking all of its mode's
# certificates: its enumeration and covering answers are then shared across alphas.
# --all-claims: a committed certificate must state every claim make prove writes (the
# largest angle, and under the standard rule the single-diagonal one).
# $(1): the certificates of a mode beyond the standard ones (check-all: the
# paper-long-edge model variant's, in certificates/paper-long-edge/).
CHECK = $(PY) certificates/check.py --all-claims certificates/corner-*.json $(1) & \
	pid=$$!; $(PY) certificates/check.py --all-claims certificates/edge-*.json $(2); \
	rc=$$?; wait $$pid && exit $$rc

# make prove: the standard rule (the mesher's), one task per balance mode in two
# processes; with --check each task's certificates go to one checker process as soon as
# the task is done, overlapping the report; its output follows the report and its worst
# exit status is the prover's.  The report's section on the paper-long-edge variant is
# read from that variant's committed summary (certificates/paper-long-edge/summary.json,
# bound to its certificates by their SHA-256); make prove-all regenerates it too.
prove: $(STAMP)
	$(PY) -m prover prove --check --warp standard

prove-all: $(STAMP)
	$(PY) -m prover prove --check --warp all

check: $(STAMP) check-3d
	@$(call CHECK,,)

# The 3D checker, one process per all-zero policy (its own enumeration is computed once
# per policy and shared by that policy's certificates; the graded shapes, seconds, with
# drop); the worst exit status wins.
CHECK_TET = certificates/check_tet.py
# ... and the surface-graded transition certificates (certificates/tet/surface/, their
# own checker, which also re-verifies the uniform certificate each relies on).
CHECK_TET_SURFACE = certificates/check_tet_surface.py
check-3d: $(STAMP)
	@rc=0; pids=; for policy in drop keep; do \
	  files=$$(ls certificates/tet/$$policy-*.json 2>/dev/null); \
	  if [ $$policy = drop ] && [ -e certificates/tet/graded-shapes.json ]; then \
	    files="$$files certificates/tet/graded-shapes.json"; fi; \
	  if [ -n "$$files" ]; then $(PY) $(CHECK_TET) $$files & pids="$$pids $$!"; fi; \
	done; \
	if [ -z "$$pids" ]; then echo "make check-3d: no certificates/tet/*.json" >&2; exit 2; fi; \
	files=$$(ls certificates/tet/surface/*.json 2>/dev/null); \
	if [ -n "$$files" ]; then $(PY) $(CHECK_TET_SURFACE) $$files & pids="$$pids $$!"; fi; \
	for pid in $$pids; do wait $$pid; r=$$?; [ $$r -gt $$rc ] && rc=$$r; done; exit $$rc

check-all: $(STAMP)
	@$(call CHECK,certificates/paper-long-edge/corner-*.json,certificates/paper-long-edge/edge-*.json)

# Coq 8.16 from Debian, when coqc is missing (root); nothing beyond its standard library.
COQ_READY = command -v coqc >/dev/null 2>&1

coq-install:
	@if $(COQ_READY); then exit 0; fi; \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "make coq: coqc is missing; as root run:" \
	       "apt-get update && apt-get install -y coq" >&2; exit 2; fi; \
	apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends coq

coq: coq-install
	$(PYTHON) coq/run.py certificates/*.json

# The 3D certificates' exact step in Coq (coq/tet/): every listed family's thirteen
# conditions over its whole box; completeness of the list is the theorem's premise.
COQ3D ?= certificates/tet/surface/tclamp-corner-0.455506.json certificates/tet/drop-0.285112-0.398822.json
coq-3d: coq-install
	nice -n 10 $(PYTHON) coq/tet/run.py $(COQ3D)

# coqchk -o re-checks every library the theorem rests on (the standard library's Reals
# too): minutes per certificate, so one by default, one at a time.
COQCHK ?= certificates/corner-drop-alpha-0.309017.json
coqchk: coq-install
	$(PYTHON) coq/run.py -j 1 --coqchk $(COQCHK)

test: $(TSTAMP)
	$(PY) -m pytest -q -n $(TEST_WORKERS) --dist loadfile

fuzz: $(TSTAMP)
	FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -q -s -m slow tests/test_fuzz.py

bench: $(BSTAMP)
	$(PY) scripts/bench.py

# the finite-element comparison: this mesher (plain, optimized), Triangle and gmsh, P1 with scikit-fem
bench-fem: $(BSTAMP)
	$(PIP) install -c constraints.txt -e ".[bench,gmsh,fem,test]"
	$(PY) scripts/bench_fem.py

bench-prove: $(STAMP)
	$(PY) scripts/bench_prove.py --repeats 3

figures: $(STAMP)
	$(PY) -m mesher figures docs/figures

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info

# make prove-3d: the 3D certificates (certificates/tet/: both published
# (alpha_long, alpha_short) pairs under both all-zero policies, and each policy's optimum
# listed in certificates/tet/search.json), byte for byte, then the prover's own re-check.
# About 64 minutes wall, 21 minutes of CPU, on a loaded 2-core machine (docs/tet-proof.md,
# section 5), so not part of make prove.
prove-3d: $(STAMP)
	$(PY) -m prover.tet prove --out certificates/tet
	$(PY) -m prover.tet check certificates/tet/drop-*.json certificates/tet/keep-*.json
	$(MAKE) prove-surface

# make prove-surface: the transition clamp rule's certificates (docs/tet-surface-proof.md,
# section 11), five beta with corner balance and one with edge balance, byte for byte, then the
# prover's own re-check and the figures of their limiting configurations (the
# minimum's, and the relied-on uniform certificate's minimum and maximum) (13 min 7 s wall, 5 min 56 s CPU, on the loaded 2-core machine). They rest on
# certificates/tet/drop-0.285112-0.398822.json (pinned by its SHA-256), so prove-3d runs
# them last.
# balance:beta:claimed min:claimed max:name; 199411/500000 = alpha_body is the least beta the
# BCC part allows (it reaches 5.71, Wang & Yu's figure), 227753/500000 the least on the 1e-6
# grid reaching 8.5 (section 13); the edge-balance one takes about 6 minutes.
SURFACE_CERTS = corner:199411/500000:5.83:161.31:0.398822 corner:2/5:5.89:161.16:0.400000 \
  corner:9/20:8.22:154.24:0.450000 corner:227753/500000:8.5:153.41:0.455506 \
  corner:23/50:8.72:152.73:0.460000 edge:23/50:8.72:152.73:0.460000
prove-surface: $(STAMP)
	@mkdir -p certificates/tet/surface
	@for c in $(SURFACE_CERTS); do \
	  bal=$${c%%:*}; r=$${c#*:}; b=$${r%%:*}; r=$${r#*:}; lo=$${r%%:*}; r=$${r#*:}; hi=$${r%%:*}; name=$${r#*:}; \
	  $(PY) -m prover.tet.surface certify --balance $$bal --beta $$b $$b $$b --claim $$lo $$hi \
	    --out certificates/tet/surface/tclamp-$$bal-$$name.json || exit 1; \
	done
	@for bal in corner edge; do \
	  $(PY) -m prover.tet.surface certify --split centred --balance $$bal --beta 9/20 9/20 9/20 \
	    --claim 8.615 151.95 --out certificates/tet/surface/tclamp-$$bal-centred-0.450000.json || exit 1; \
	done
	cd certificates/tet/surface && sha256sum tclamp-*.json > SHA256SUMS
	$(PY) -m prover.tet.surface recheck certificates/tet/surface/tclamp-*.json
	$(PY) scripts/figure_tet_surface_limit.py certificates/figures/tet-surface-limit-corner.png \
	  0.398822 0.455506 0.46
	$(PY) scripts/figure_tet_uniform_limit.py certificates/tet/drop-0.285112-0.398822.json \
	  certificates/figures/tet-uniform-limit-drop-0.285112-0.398822.png
