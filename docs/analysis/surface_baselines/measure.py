"""The surface baselines' table: lee_buss:tuned and seraji_colbaugh:tuned along the normal estimate, and the
oracle's ceiling estimate, on draws of surface/train and surface/test (see README.md here).

    .venv/bin/python docs/analysis/surface_baselines/measure.py [--draws 12] [--steps N]
        [--controllers a,b,oracle:default] [--json FILE]

The wrist reading contains the contact spring (added to MuJoCo's sensor reading by the env: an actuator
on a site is invisible to MuJoCo's force sensor) and friction, with the scenario's sensor model and delay.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import subprocess
import time

import numpy as np

from baselines.registry import make_controller
from baselines.surface_rollout import normal_error_deg, run_surface_episode
from fti_env.surface_tracking_v0 import SurfaceTrackingEnv

CONTROLLERS = ("lee_buss:tuned@surface", "seraji_colbaugh:tuned@surface", "oracle:default")
FAMILIES = ("surface/train", "surface/test")


def measure(draws: int = 12, steps: int | None = None, controllers=CONTROLLERS) -> dict:
    """{family: {controller: [per-draw results]}}; draw i is the family's draw at env seed i."""
    out: dict = {}
    for family in FAMILIES:
        env = SurfaceTrackingEnv(family)
        out[family] = {}
        for spec in controllers:
            rows = []
            for seed in range(draws):
                ep = run_surface_episode(env, make_controller(spec), seed=seed, max_steps=steps)
                rows.append({"seed": seed, "scenario": env.scenario.name, "score": ep["score"],
                             "rmse_n": ep["rmse_n"], "failed": ep["termination_reason"],
                             "normal_error_deg": normal_error_deg(ep),
                             "nominal_error_deg": normal_error_deg(ep, "normal_nominal"), "steps": ep["steps"]})
            out[family][spec] = rows
    return out


def table(results: dict) -> str:
    head = ("| family | controller | mean RMSE f_n (N) | mean score | failed | normal-estimate error (deg) "
            "| nominal normal's error (deg) |")
    lines = [head, "|---|---|---|---|---|---|---|"]
    for family, per in results.items():
        best_law = -math.inf
        for spec, rows in per.items():
            score = float(np.mean([r["score"] for r in rows]))
            rmse = float(np.mean([r["rmse_n"] for r in rows]))
            failed = sum(r["failed"] is not None for r in rows)
            errs = []
            for key in ("normal_error_deg", "nominal_error_deg"):
                err = [r[key] for r in rows if not math.isnan(r[key])]
                errs.append(f"{np.mean(err):.2f}" if err else "-")
            lines.append(f"| {family} | {spec} | {rmse:.2f} | {score:.1f} | {failed}/{len(rows)} | {errs[0]} "
                         f"| {errs[1]} |")
            if not spec.startswith("oracle"):
                best_law = max(best_law, score)
        oracle = float(np.mean([r["score"] for r in per["oracle:default"]]))
        lines.append(f"| {family} | oracle margin over the best law | | {oracle - best_law:+.1f} | | | |")
    return "\n".join(lines)


def _uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True, check=False).stdout.strip()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=12)
    ap.add_argument("--steps", type=int, default=None, help="cut each episode after this many control steps")
    ap.add_argument("--controllers", default=",".join(CONTROLLERS), help="comma-separated names; the oracle last")
    ap.add_argument("--json", default=None, help="write the per-draw results here")
    args = ap.parse_args()
    t0 = time.time()
    load0 = _uptime()
    res = measure(args.draws, args.steps, args.controllers.split(","))
    print(table(res))
    with open("/proc/cpuinfo") as fh:
        cpu = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), platform.processor())
    print(f"\n{cpu}; {time.time() - t0:.0f} s; load before: {load0}; after: {_uptime()}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=1)


if __name__ == "__main__":
    main()
