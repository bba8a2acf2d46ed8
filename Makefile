# pta-robot: every target sets itself up; only Python 3.11+ and make are needed.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
CONFIG ?= config.yaml
ARGS   ?=

.PHONY: venv run test bench sim-robot collect-fm collect-im models clean

venv: $(STAMP)

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "pta-robot needs Python >= 3.11, found " + sys.version.split()[0])'
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev]'
	@touch $(STAMP)

run: $(STAMP)
	$(PY) -m robot run --config $(CONFIG) $(ARGS)

test: $(STAMP)
	$(PY) -m pytest $(ARGS)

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

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
