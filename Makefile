# Every target bootstraps .venv itself: a fresh clone needs only python3 (>= 3.10) and make.
VENV   := .venv
PY     := $(VENV)/bin/python
FTI    := $(VENV)/bin/fti
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test test-slow check-wheel bench leaderboard tune paper stability inner-loop pretrained clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	# the CPU wheel first, so no dependency pulls a multi-GB CUDA build of torch
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -e ".[test,zoo,ray]"
	touch $(STAMP)

demo: $(STAMP)      ## the main job: paper suite, figures and a video in runs/demo/
	$(FTI) demo --out runs/demo

test: $(STAMP)      ## the default test suite (no slow tests)
	$(PY) -m pytest -q -n 2

test-slow: $(STAMP) ## training and long benchmark tests
	$(PY) -m pytest -q -m slow

WHEEL_DIR := $(abspath .build/wheel-check)
check-wheel: $(STAMP) ## build the wheel, install it in a fresh venv, run the main job from outside the checkout
	rm -rf $(WHEEL_DIR) && mkdir -p $(WHEEL_DIR)/outside
	$(PY) -m build --outdir $(WHEEL_DIR)/dist . >/dev/null
	python3 -m venv $(WHEEL_DIR)/venv
	$(WHEEL_DIR)/venv/bin/pip install -q torch==2.13.0
	$(WHEEL_DIR)/venv/bin/pip install -q $(WHEEL_DIR)/dist/*.whl
	sleep 1 && touch $(WHEEL_DIR)/installed.stamp
	cd $(WHEEL_DIR)/outside && $(WHEEL_DIR)/venv/bin/python -c "import gymnasium as gym, fti; gym.make('FTI/ForceTracking-v0'); gym.make('FTI/GainTuning-v0'); print('wheel: envs ok')"
	cd $(WHEEL_DIR)/outside && $(WHEEL_DIR)/venv/bin/fti demo --out $(WHEEL_DIR)/outside/demo
	cd $(WHEEL_DIR)/outside && $(WHEEL_DIR)/venv/bin/fti eval --policy ppo --suite paper --quiet --out $(WHEEL_DIR)/outside/results/ppo.json
	cd $(WHEEL_DIR)/venv/lib/python3*/site-packages && find fti fti_env agents baselines -type f -newer $(WHEEL_DIR)/installed.stamp -not -name '*.pyc' -not -name '*.nbi' -not -name '*.nbc' > $(WHEEL_DIR)/written.txt
	test ! -s $(WHEEL_DIR)/written.txt || (echo "check-wheel: a command wrote into the installed package:" && cat $(WHEEL_DIR)/written.txt && exit 1)
	@echo "check-wheel: ok"

bench: $(STAMP)
	$(FTI) bench

RESULTS := runs/results
BASELINES := pure_impedance:paper lee_buss:paper lee_buss:paper_sampled lee_buss:tuned admittance_pi:tuned seraji_colbaugh:tuned jung_hsia_bonitz:tuned duan_variable_damping:tuned
POLICIES := ppo sac
METHODS := residual_v1 residual_sc residual_sc_dr residual_lb gain_v1 direct

# on the batched plant (fti eval --backend batched): each suite's baselines, policies and trained methods (all
# their seeds) in one run (one batch, each its own results file: <controller>.json with ':' as '-',
# method-<method>.json); the same results as --backend pool, faster
leaderboard: $(STAMP) ## every baseline and pretrained policy on paper, dev and test, every trained method (all its seeds) on each suite -> LEADERBOARD.md
	for suite in paper dev test; do \
	  $(FTI) eval $(BASELINES) $(addprefix policy:,$(POLICIES)) --methods $(addprefix agents/trained/,$(METHODS)) \
	    --suite $$suite --backend batched --quiet --out-dir $(RESULTS)/$$suite || exit 1; \
	done
	$(FTI) leaderboard $(RESULTS)/paper $(RESULTS)/dev $(RESULTS)/test --out LEADERBOARD.md

tune: $(STAMP)      ## re-run the gain search of every tunable baseline (writes configs/tuned/)
	$(FTI) tune lee_buss admittance_pi seraji_colbaugh jung_hsia_bonitz duan_variable_damping

paper: $(STAMP)     ## continuous-time reproduction of the paper's numbers and figures
	$(PY) -m fti.studies.paper_continuous

stability: $(STAMP) ## sampled-loop stability limit and the k_e sweep on the arm
	$(PY) -m fti.studies.sampled_stability

inner-loop: $(STAMP) ## the inner loop's stiffness, bandwidth, chatter onset and error share (docs/inner_loop.md)
	$(PY) -m fti.studies.inner_loop

clean:
	rm -rf runs .pytest_cache .build
