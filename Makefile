# pta-robot: every target sets itself up; only Python 3.11+ and make are needed.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
CONFIG ?= config.yaml
ARGS   ?=

.PHONY: venv run test browser bench sim-robot collect-fm collect-im models experiment clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "pta-robot needs Python >= 3.11, found " + sys.version.split()[0])'
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev,dask]'
	@touch $(STAMP)

run: $(STAMP)
	$(PY) -m robot run --config $(CONFIG) $(ARGS)

test: $(STAMP) browser
	$(PY) -m pytest $(ARGS)

# The live view's browser test drives Debian's chromium + chromium-driver: installed here when
# missing and the machine allows it (root, apt-get); where it cannot, that test fails saying how.
browser:
	@command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1 || \
	  { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 && \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver) \
	    >/dev/null 2>&1 || echo "make: could not install chromium chromium-driver (needs root and apt-get)"; }

bench: $(STAMP)
	$(PY) -m tools.bench $(ARGS)

sim-robot: $(STAMP)
	$(PY) -m robot sim-robot --config $(CONFIG) --tcp 127.0.0.1:8101 $(ARGS)

collect-fm: $(STAMP)
	$(PY) -m robot collect-fm --config $(CONFIG) $(ARGS)

collect-im: $(STAMP)
	$(PY) -m robot collect-im --config $(CONFIG) $(ARGS)

models: $(STAMP)
	$(PY) -m tools.make_models --config $(CONFIG) $(ARGS)

experiment: $(STAMP)
	$(PY) -m tools.experiment --config $(CONFIG) $(ARGS)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
