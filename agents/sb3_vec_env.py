"""Stable-Baselines3 on a native Gymnasium vector env: :class:`Sb3VecEnv` adapts a
Gymnasium 1.x ``VectorEnv`` (next-step autoreset, ``options["reset_mask"]``; e.g.
:class:`fti_env.vector_env.ForceTrackingVectorEnv`) to SB3's ``VecEnv`` API.

SB3 expects what its ``DummyVecEnv`` does: a sub-env that ends is reset in the
same ``step_wait``, its last observation in ``info["terminal_observation"]``,
``info["TimeLimit.truncated"]`` set, rewards as float32. The adapter steps the
vector env, then resets the ended sub-envs at once through ``reset_mask`` (no
seed: each continues its own generator, as ``DummyVecEnv``'s ``env.reset()``),
so an SB3 run on ``Sb3VecEnv`` sees exactly what it sees on ``DummyVecEnv`` over
the single envs (``tests/test_sb3_vec_env.py`` checks it bit for bit).

    from agents.sb3_vec_env import make_sb3_vec_env
    venv = make_sb3_vec_env("FTI/ForceTracking-v0", n_envs=8, seed=0, env_kwargs={"scenario": "random/train"})
    PPO("MlpPolicy", venv).learn(100_000)

``VecNormalize`` and SB3's other ``VecEnvWrapper`` s wrap it as any ``VecEnv``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from fti_env.validation import ConfigError, as_int


class Sb3VecEnv(VecEnv):
    """SB3 ``VecEnv`` over a Gymnasium ``VectorEnv`` with next-step autoreset (see the module docstring)."""

    def __init__(self, venv: gym.vector.VectorEnv):
        mode = venv.metadata.get("autoreset_mode")
        if mode not in (AutoresetMode.NEXT_STEP, AutoresetMode.NEXT_STEP.value):
            raise ConfigError(f"venv: Sb3VecEnv needs a next-step autoreset vector env, got autoreset_mode {mode!r}")
        self.venv = venv
        self._actions: np.ndarray | None = None
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)

    # ------------------------------------------------------------------ VecEnv API
    def reset(self):
        seeds = self._seeds
        seed = None if all(s is None for s in seeds) else [None if s is None else int(s) for s in seeds]
        options = self._options
        if any(options) and any(o != options[0] for o in options):
            raise ConfigError("options: Sb3VecEnv passes one options dict to every sub-env; got different ones")
        obs, info = self.venv.reset(seed=seed, options=dict(options[0]) if options[0] else None)
        self.reset_infos = self._split(info)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs, *self.action_space.shape)

    def step_wait(self):
        obs, rewards, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        infos = self._split(info)
        for i in range(self.num_envs):
            infos[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        if dones.any():
            for i in np.flatnonzero(dones):
                infos[i]["terminal_observation"] = obs[i].copy()
            reset_obs, reset_info = self.venv.reset(options={"reset_mask": dones})
            obs[dones] = reset_obs[dones]
            fresh = self._split(reset_info)
            for i in np.flatnonzero(dones):
                self.reset_infos[i] = fresh[i]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        value = getattr(self.venv, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        raise AttributeError(f"set_attr({attr_name!r}): the sub-envs of a batched env share one object")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        raise AttributeError(f"env_method({method_name!r}): the sub-envs of a batched env are not separate objects")

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    # ------------------------------------------------------------------ helpers
    def _split(self, info: dict) -> list[dict]:
        """Gymnasium's dict of arrays with ``_key`` masks to SB3's list of per-env dicts."""
        out: list[dict] = [{} for _ in range(self.num_envs)]
        for key, values in info.items():
            if key.startswith("_"):
                continue
            mask = info.get("_" + key)
            # a 1-D array's tolist() gives each element as v.item() would (objects as they are)
            rows = values.tolist() if isinstance(values, np.ndarray) and values.ndim == 1 else [
                v.item() if isinstance(v, np.generic) else v for v in values]
            for i in (range(self.num_envs) if mask is None else np.flatnonzero(mask).tolist()):
                out[i][key] = rows[i]
        return out


def make_sb3_vec_env(env_id: str, n_envs: int, seed: int | None = None, env_kwargs: dict | None = None,
                     nthread: int = 1) -> Sb3VecEnv:
    """An SB3 ``VecEnv`` of ``n_envs`` sub-envs of ``env_id`` on its native vector env (its ``vector_entry_point``);
    ``seed`` seeds sub-env i with ``seed + i`` at the first reset, as SB3's ``make_vec_env``; ``nthread``: the
    threads the batched plant's physics steps on (results do not depend on it)."""
    n_envs = as_int("n_envs", n_envs, low=1)
    spec = gym.spec(env_id)
    if spec.vector_entry_point is None:
        raise ConfigError(f"env_id: {env_id!r} has no native vector env (vector_entry_point); "
                          "use SB3's make_vec_env with DummyVecEnv")
    nthread = as_int("nthread", nthread, low=1)
    kwargs = {**(env_kwargs or {}), **({"nthread": nthread} if nthread > 1 else {})}
    venv = gym.make_vec(env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **kwargs)
    out = Sb3VecEnv(venv)
    if seed is not None:
        out.seed(int(seed))
    return out
