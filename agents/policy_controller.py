"""A trained gain-scheduling policy as a controller, interchangeable with the baselines.

``load_policy_controller("ppo")`` loads ``agents/pretrained/ppo/`` (``model.zip``,
``vecnormalize.pkl``, ``config.yml``); any other argument is a path to a policy
``.zip`` (with ``vecnormalize.pkl`` and ``config.yml`` beside it when the run
used them, as ``fti train`` writes). At the control rate the controller runs
the Lee & Buss law; every ``control_steps_per_decision`` steps it builds the
same features as ``FTI/GainTuning-v0`` (:mod:`agents.gain_schedule`) and asks
the policy (deterministic) for new gains, exactly as during training.
"""

from __future__ import annotations

import pickle
import zipfile
from pathlib import Path

import numpy as np
import yaml

from agents.gain_schedule import N_ACTIONS, N_FEATURES, GainScheduler
from fti_env.validation import ConfigError

PRETRAINED_DIR = Path(__file__).resolve().parent / "pretrained"
ALGOS = ("ppo", "sac")


class PolicyController:
    name = "policy"

    def __init__(self, model, obs_normalizer, control_steps_per_decision: int, label: str):
        self.model = model
        self.normalizer = obs_normalizer
        self.n = int(control_steps_per_decision)
        self.label = label
        self.schedule = GainScheduler(self.n)

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        self._dt_s, self._x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self._k = 0

    def _decide(self, feats: np.ndarray) -> None:
        if self.normalizer is not None:
            feats = self.normalizer.normalize_obs(feats)
        action, _ = self.model.predict(feats, deterministic=True)
        self.schedule.decide(np.asarray(action, dtype=np.float32).reshape(-1))

    def act(self, obs: np.ndarray) -> np.ndarray:
        # the same call sequence as FTI/GainTuning-v0: reset -> (decide, n x (act, observe), features)
        if self._k == 0:
            self._decide(self.schedule.reset(obs, self._dt_s, self._x_dc_scale_m))
        else:
            self.schedule.observe(obs)
            if self._k % self.n == 0:
                self._decide(self.schedule.features())
        self._k += 1
        return self.schedule.act(obs)

    def trace(self) -> dict[str, float]:
        g = self.schedule.gains
        return {**self.schedule.law.trace(), "k_f": g.k_f, "k_v_s": g.k_v_s, "b_n_s_per_m": g.b_n_s_per_m}


def _policy_files(spec: str) -> tuple[Path, Path, Path]:
    if spec in ALGOS:
        folder = PRETRAINED_DIR / spec
        return folder / "model.zip", folder / "vecnormalize.pkl", folder / "config.yml"
    path = Path(spec)
    return path, path.parent / "vecnormalize.pkl", path.parent / "config.yml"


def load_policy_controller(spec: str) -> PolicyController:
    """A controller from a pretrained name (``ppo``, ``sac``) or a policy .zip path; clear errors otherwise."""
    from stable_baselines3 import PPO, SAC

    model_path, norm_path, cfg_path = _policy_files(spec)
    if not model_path.is_file():
        raise ConfigError(f"policy: {str(model_path)!r} does not exist; give 'ppo', 'sac' or a policy .zip")
    cfg = {}
    if cfg_path.is_file():
        try:
            cfg = yaml.safe_load(cfg_path.read_text()) or {}
        except yaml.YAMLError as exc:
            raise ConfigError(f"policy: {cfg_path}: malformed YAML ({exc})") from None
    algo = str(cfg.get("algo", spec if spec in ALGOS else "ppo")).lower()
    if algo not in ALGOS:
        raise ConfigError(f"policy: {cfg_path}: algo {algo!r} is not one of {list(ALGOS)}")
    if not zipfile.is_zipfile(model_path):
        raise ConfigError(f"policy: {model_path} is not a stable-baselines3 policy file (not a zip archive)")
    try:
        model = {"ppo": PPO, "sac": SAC}[algo].load(model_path, device="cpu")
    except Exception as exc:  # SB3 raises many kinds on a corrupt archive
        raise ConfigError(f"policy: {model_path} could not be loaded as a {algo.upper()} policy "
                          f"({type(exc).__name__}: {exc})") from None
    if model.observation_space.shape != (N_FEATURES,) or model.action_space.shape != (N_ACTIONS,):
        raise ConfigError(f"policy: {model_path} was trained for observations {model.observation_space.shape} and "
                          f"actions {model.action_space.shape}; FTI/GainTuning-v0 needs ({N_FEATURES},) and "
                          f"({N_ACTIONS},)")
    normalizer = None
    if norm_path.is_file():
        try:
            with open(norm_path, "rb") as fh:
                normalizer = pickle.load(fh)
            normalizer.normalize_obs(np.zeros(N_FEATURES, dtype=np.float32))
        except Exception as exc:
            raise ConfigError(f"policy: {norm_path} is not a VecNormalize file ({type(exc).__name__}: {exc})") from None
    n = int(cfg.get("env_kwargs", {}).get("control_steps_per_decision", 10))
    return PolicyController(model, normalizer, n, label=f"policy:{spec}")
