# Two commands do everything on a fresh clone: `make verify` and `make test`.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: verify verify-full test bench clean browser

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

# One 1-thread worker process per core (the cases are independent; tests/test_harness.py shows worker
# processes giving the in-process numbers on its suite, but a chaotic case can part at round-off: the
# jittered start read steady at t = 45.5 in a worker and 37.5 in process, README); JOBS=1 runs in process.
JOBS ?= $(shell nproc 2>/dev/null || echo 1)

verify: $(STAMP)
	$(VENV)/bin/sphv verify --suite quick --out reports/verify --jobs $(JOBS)

# The full suite: every accuracy goal at its resolution; long runs come from verification/records/full.
verify-full: $(STAMP)
	$(VENV)/bin/sphv verify --suite full --out reports/verify-full --jobs $(JOBS)

# Headless Chromium for the report test: installed from Debian only in CI, as root, within 5 minutes;
# otherwise that test skips and says why.
browser:
	@command -v chromium >/dev/null 2>&1 || { [ "$${CI:-}" = true ] && [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 \
	  && timeout 300 sh -c 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium' >/dev/null 2>&1 \
	  || echo "make test: no chromium (the report screenshot test will skip)"; }

# pytest exits 5 when it collects no test: say so, and fail.
test: $(STAMP) browser
	@$(PY) -m pytest -q; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "make test: pytest collected no tests (exit 5)" >&2; fi; \
	exit $$rc

bench: $(STAMP)
	$(VENV)/bin/sphv bench

clean:
	rm -rf $(VENV) reports/*.md reports/*.json runs .cache
