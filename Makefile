# pta-robot: every target sets itself up; only Python 3.11+ and make are needed.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
CONFIG ?= config.yaml
ARGS   ?=

.PHONY: venv run test browser bench soak sim-robot collect-fm collect-im models refit experiment clean install-service

venv: $(STAMP)

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "pta-robot needs Python >= 3.11, found " + sys.version.split()[0])'
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -e '.[dev,dask]'
	@touch $(STAMP)

# make run: the supervisor on the simulated Pioneer (over its pty) in a straight corridor, recording on,
# the live view on (its address printed before the first cycle; RUN_LIVEVIEW_PORT=0 takes any free port;
# ARGS='--keep-serving 600' keeps the page up after the run, Ctrl-C ends it); without a trained IM
# (models/im.npz, make models) the hand-set one (tools/im/hand_im.py) drives
RUN_WORLD ?= data/supervisor/corridor-straight.yaml
RUN_OUT   ?= runs/make-run
RUN_IM    ?= $(if $(wildcard models/im.npz),,--im models/im-hand.npz)
RUN_LIVEVIEW_PORT ?= 8102
run: $(STAMP)
	$(PY) -m robot run --config $(CONFIG) --world $(RUN_WORLD) --out $(RUN_OUT) --record $(RUN_IM) \
	  --liveview --liveview-port $(RUN_LIVEVIEW_PORT) $(ARGS)

# make install-service: the systemd unit for the project copied to PREFIX, run by the venv PREFIX/.venv
PREFIX ?= /opt/pta-robot
UNIT_DIR ?= /etc/systemd/system
install-service:
	@echo "installing pta-robot.service for $(PREFIX), venv $(PREFIX)/.venv/bin/python, into $(UNIT_DIR)"
	@test -x $(PREFIX)/.venv/bin/python || { echo "no venv at $(PREFIX)/.venv: copy the project to $(PREFIX) and run make -C $(PREFIX) venv"; exit 1; }
	sed 's#/opt/pta-robot#$(PREFIX)#g' systemd/pta-robot.service > $(UNIT_DIR)/pta-robot.service
	systemd-analyze verify $(UNIT_DIR)/pta-robot.service
	@if [ '$(UNIT_DIR)' = /etc/systemd/system ]; then systemctl daemon-reload && systemctl enable pta-robot.service && echo 'enabled: systemctl start pta-robot'; fi

# make test: the whole suite in parallel (pytest-xdist; tests/conftest.py compiles the numba code
# once before the workers start; tests sharing one expensive run are kept on one worker by loadgroup).
# Two workers a core: many tests wait on a simulated robot's clock or a child process, not the CPU
# (on 2 cores: 146 s of test time with 4 workers, 189 s with 2). TEST_WORKERS=N to choose.
TEST_WORKERS ?= $(shell echo $$(( $$(nproc 2>/dev/null || echo 1) * 2 )))
test: $(STAMP) browser
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadgroup $(ARGS)

# The live view's browser test drives Debian's chromium + chromium-driver: installed here when
# missing and the machine allows it (root, apt-get); where it cannot, that test fails saying how.
browser:
	@command -v chromium >/dev/null 2>&1 && command -v chromedriver >/dev/null 2>&1 || \
	  { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 && \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver) \
	    >/dev/null 2>&1 || echo "make: could not install chromium chromium-driver (needs root and apt-get)"; }

bench: $(STAMP)
	$(PY) -m tools.bench $(ARGS)

# make soak: a simulated lab day (tools/soak/): the service as systemd runs it, over the simulated
# Pioneer's pty, arrangement after arrangement and fault after fault; 8 robot hours at time scale 8
# take about an hour; report under runs/soak (ARGS='--hours 1' for a shorter day)
soak: $(STAMP)
	$(PY) -m tools.soak $(ARGS)

sim-robot: $(STAMP)
	$(PY) -m robot sim-robot --config $(CONFIG) --tcp 127.0.0.1:8101 $(ARGS)

collect-fm: $(STAMP)
	$(PY) -m robot collect-fm --config $(CONFIG) $(ARGS)

collect-im: $(STAMP)
	$(PY) -m robot collect-im --config $(CONFIG) $(ARGS)

models: $(STAMP)
	$(PY) -m tools.make_models --config $(CONFIG) $(ARGS)

# make refit: the models again from the supervisor's recordings (python -m robot refit, tools/refit/):
# by default what `make run` recorded (its data folder's record/; REFIT_FROM='DIR...' for others),
# written with refit.yaml (provenance, held-out scores, decision) to REFIT_OUT; ARGS='--install'
# installs them into models/ when better beyond noise, the set they replace kept in models/previous/
# (`python -m robot refit --rollback` brings it back)
REFIT_FROM ?= $(RUN_OUT)
REFIT_OUT  ?= models-new
refit: $(STAMP)
	$(PY) -m robot refit --config $(CONFIG) --from $(REFIT_FROM) --out $(REFIT_OUT) $(ARGS)

experiment: $(STAMP)
	$(PY) -m tools.experiment --config $(CONFIG) $(ARGS)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
