# Default target prints help. Every target creates and uses its own virtual environment.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip --disable-pip-version-check -q
STAMP  := $(VENV)/.installed
TSTAMP := $(VENV)/.installed-test
BSTAMP := $(VENV)/.installed-bench
FUZZ_EXAMPLES ?= 20000

.PHONY: help prove check test fuzz bench figures clean

help:
	@echo "make prove    regenerate the certificates and REPORT.md, then check them"
	@echo "make check    re-verify the committed certificates with the exact checker"
	@echo "make test     run the test suite (installs the test extras)"
	@echo "make fuzz     long Hypothesis run (FUZZ_EXAMPLES=$(FUZZ_EXAMPLES))"
	@echo "make bench    mesher benchmark against Triangle"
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

# The checker runs as two processes (one per balance mode) on the two cores.
# certificates/paper-long-edge/ holds the certificates of the paper-long-edge model variant.
CHECK = $(PY) certificates/check.py certificates/corner-*.json \
	certificates/paper-long-edge/corner-*.json & pid=$$!; \
	$(PY) certificates/check.py certificates/edge-*.json \
	certificates/paper-long-edge/edge-*.json; rc=$$?; \
	wait $$pid && exit $$rc

prove: $(STAMP)
	$(PY) -m prover prove
	@$(CHECK)

check: $(STAMP)
	@$(CHECK)

test: $(TSTAMP)
	$(PY) -m pytest -q

fuzz: $(TSTAMP)
	FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PY) -m pytest -q -s -m slow tests/test_fuzz.py

bench: $(BSTAMP)
	$(PY) scripts/bench.py

figures: $(STAMP)
	$(PY) -m mesher figures docs/figures

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis build *.egg-info
