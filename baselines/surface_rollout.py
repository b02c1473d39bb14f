"""Run one episode of a surface controller (:class:`baselines.along_normal.SurfaceController`) on
``FTI/SurfaceTracking-v0`` and score it.

Only a controller with ``privileged = True`` (the oracle) is passed ``info`` (``observe_info``, after the
reset and after every step); every other one sees the observations and, at the reset, x_d's depth below
the path (``x_d_depth_m``, part of the command's definition; the 1-D task observes x_d itself).

The score is the 1-D task's form on the normal force: ``100 (1 - RMS(f_n - f_d) / RMS(f_d))`` over the
episode's control samples (f_n the true normal force), -100 for an episode that terminates.
"""

from __future__ import annotations

import math

import numpy as np

from baselines.along_normal import NORMAL

FAILED_SCORE = -100.0


def run_surface_episode(env, controller, seed: int | None = None, scenario=None,
                        max_steps: int | None = None) -> dict:
    """Roll ``controller`` out on ``env`` (``FTI/SurfaceTracking-v0``, wrapped or not) until it ends (or for
    ``max_steps``); only a privileged controller (the oracle) is handed each step's ``info``.

    Returns per-step arrays (``f_n``, ``f_d``, ``normal_true``, ``normal_nominal``, ``n_hat`` where the
    controller has one),
    ``termination_reason``, ``rmse_n`` and ``score``."""
    options = None if scenario is None else {"scenario": scenario}
    obs, info = env.reset(seed=seed, options=options)
    privileged = bool(getattr(controller, "privileged", False))
    u = env.unwrapped
    controller.reset(u.dt, u.task.x_dc_scale_m, float(info["x_d_depth_m"]))
    f_n, f_d, n_true, n_hat = [info["f_n_true_n"]], [info["f_d_n"]], [info["normal_true"]], []
    n_nominal = [obs[NORMAL].astype(float)]
    reason = None
    k = 0
    while True:
        if privileged:
            controller.observe_info(info)
        action = controller.act(obs)
        if hasattr(controller, "n_hat"):
            n_hat.append(controller.n_hat)
        obs, _, terminated, truncated, info = env.step(action)
        k += 1
        f_n.append(info["f_n_true_n"])
        f_d.append(info["f_d_n"])
        n_true.append(info["normal_true"])
        n_nominal.append(obs[NORMAL].astype(float))
        if terminated or truncated or (max_steps is not None and k >= max_steps):
            reason = info.get("termination_reason") if terminated else None
            break
    f_n, f_d = np.asarray(f_n), np.asarray(f_d)
    rmse = float(np.sqrt(np.mean((f_n - f_d) ** 2)))
    score = FAILED_SCORE if reason is not None else 100.0 * (1.0 - rmse / float(np.sqrt(np.mean(f_d**2))))
    out = {"f_n": f_n, "f_d": f_d, "normal_true": np.asarray(n_true), "normal_nominal": np.asarray(n_nominal),
           "termination_reason": reason,
           "rmse_n": rmse, "score": score, "steps": k}
    if n_hat:
        out["n_hat"] = np.asarray(n_hat)  # the estimate each action used, beside normal_true[:-1]
    return out


def normal_error_deg(episode: dict, estimate: str = "n_hat") -> float:
    """Mean angle (degrees) between the controller's estimate (or ``estimate="normal_nominal"``: the nominal
    normal) and the true normal over the steps an action used, in contact (true force above 1 N); NaN
    without an estimate or without contact."""
    if "n_hat" not in episode:
        return math.nan
    n_hat = episode[estimate][: len(episode["n_hat"])]
    n_true = episode["normal_true"][: len(n_hat)]
    contact = episode["f_n"][: len(n_hat)] > 1.0
    if not contact.any():
        return math.nan
    cos = np.clip(np.sum(n_hat[contact] * n_true[contact], axis=1), -1.0, 1.0)
    return float(np.degrees(np.mean(np.arccos(cos))))
