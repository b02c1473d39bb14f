# Every target bootstraps .venv itself: a fresh clone needs only python3 (>= 3.10) and make.
VENV   := .venv
PY     := $(VENV)/bin/python
FTI    := $(VENV)/bin/fti
STAMP  := $(VENV)/.installed
export MUJOCO_GL ?= egl

.PHONY: demo test test-slow check-wheel bench leaderboard tune paper stability inner-loop pretrained clean

$(STAMP): pyproject.toml constraints.txt
	python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	# the CPU wheel first, so no dependency pulls a multi-GB CUDA build of torch
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -c constraints.txt -e ".[test,zoo,ray,rl]"
	touch $(STAMP)

demo: $(STAMP)      ## the main job: paper suite, figures and a video in runs/demo/
	$(FTI) demo --out runs/demo

test: $(STAMP)      ## the default test suite (no slow tests)
	$(PY) -m pytest -q -n 2

test-slow: $(STAMP) ## training and long benchmark tests
	$(PY) -m pytest -q -m slow

WHEEL_DIR := $(abspath .build/wheel-check)
WHEEL_PY  := $(WHEEL_DIR)/venv/bin/python
WHEEL_FTI := $(WHEEL_DIR)/venv/bin/fti
# the shell prelude of the import checks below: torch and stable-baselines3 must not be imported
NO_RL := import sys; rl = sorted(m for m in sys.modules if m.split('.')[0] in ('torch', 'stable_baselines3', 'tensorboard')); assert not rl, rl
# build the wheel and install it in a fresh venv; from a folder outside the checkout run, first with the package
# alone (no extra: no torch), the env, the classical laws and the one-line error of a learned policy, then with
# every extra, every command of the README (.ci/readme_commands.py lists them); no command may write into the
# installed package
check-wheel: $(STAMP) ## build the wheel, install it in a fresh venv, run every README command from outside the checkout
	rm -rf $(WHEEL_DIR) && mkdir -p $(WHEEL_DIR)/outside
	$(PY) -m build --outdir $(WHEEL_DIR)/dist . >/dev/null
	python3 -m venv $(WHEEL_DIR)/venv
	$(WHEEL_DIR)/venv/bin/pip install -q -c constraints.txt $(WHEEL_DIR)/dist/*.whl
	sleep 1 && touch $(WHEEL_DIR)/installed.stamp
	cd $(WHEEL_DIR)/outside && $(WHEEL_PY) -c "import gymnasium as gym, fti, fti_env, baselines; [gym.make(i) for i in gym.registry if i.startswith('FTI/')]; $(NO_RL); print('wheel, no extra: every env id, no torch')"
	cd $(WHEEL_DIR)/outside && $(WHEEL_FTI) eval lee_buss:tuned --suite paper --quiet --out results/lee_buss.json >/dev/null
	cd $(WHEEL_DIR)/outside && { $(WHEEL_FTI) eval --policy ppo --suite paper 2>policy.err; test $$? -eq 2; } && cat policy.err \
	  && test "$$(cat policy.err)" = 'fti eval: error: --policy needs the rl extra: pip install "fti[rl]"'
	# the CPU wheel of torch first, so no extra pulls a multi-GB CUDA build
	$(WHEEL_DIR)/venv/bin/pip install -q torch==2.13.0
	$(WHEEL_DIR)/venv/bin/pip install -q -c constraints.txt "$$(ls $(WHEEL_DIR)/dist/*.whl)[all]"
	cd $(WHEEL_DIR)/outside && $(WHEEL_PY) -c "import fti; $(NO_RL); print('wheel, every extra: import fti imports no torch')"
	cd $(WHEEL_DIR)/outside && $(WHEEL_FTI) eval --policy ppo --suite paper --quiet --out results/ppo.json >/dev/null
	$(WHEEL_PY) .ci/readme_commands.py README.md --bin $(WHEEL_DIR)/venv/bin --cwd $(WHEEL_DIR)/outside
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
leaderboard: $(STAMP) ## every baseline and pretrained policy on paper, dev and test, every trained method (all its seeds) on each suite -> LEADERBOARD.md, LEADERBOARD.html
	for suite in paper dev test; do \
	  $(FTI) eval $(BASELINES) $(addprefix policy:,$(POLICIES)) --methods $(METHODS) \
	    --suite $$suite --backend batched --quiet --out-dir $(RESULTS)/$$suite --force || exit 1; \
	done
	# and every accepted submission, submissions/<name>/ (docs/submitting.md); none: the same command without them
	$(FTI) leaderboard $(RESULTS)/paper $(RESULTS)/dev $(RESULTS)/test $(wildcard submissions/*/) --out LEADERBOARD.md
	$(FTI) leaderboard $(RESULTS)/paper $(RESULTS)/dev $(RESULTS)/test $(wildcard submissions/*/) --format html --out LEADERBOARD.html
	$(PY) docs/generated_tables.py  # the README and docs copies of its tables

tune: $(STAMP)      ## re-run the gain search of every tunable baseline (replaces the shipped configs/tuned/)
	$(FTI) tune lee_buss admittance_pi seraji_colbaugh jung_hsia_bonitz duan_variable_damping --out-dir configs/tuned --force

paper: $(STAMP)     ## continuous-time reproduction of the paper's numbers and figures
	$(PY) -m fti.studies.paper_continuous

stability: $(STAMP) ## sampled-loop stability limit and the k_e sweep on the arm
	$(PY) -m fti.studies.sampled_stability

inner-loop: $(STAMP) ## the inner loop's stiffness, bandwidth, chatter onset and error share (docs/inner_loop.md)
	$(PY) -m fti.studies.inner_loop

clean:
	rm -rf runs .pytest_cache .build
