"""``fti demo``, the README's main job: the paper suite with the reference laws.

Runs ``lee_buss:paper`` (the paper's gains, sampled at 500 Hz), ``lee_buss:tuned``
and ``pure_impedance:paper`` on the seven section-4 presets, prints the
leaderboard table, and writes to the output folder: one paper-style figure per
scenario (position tracking, contact force, k(t), e_f), a metric chart, the
results JSON files, and a video of ``lee_buss:tuned`` on ``paper/fig11``.
"""

from __future__ import annotations

from pathlib import Path

DEMO_CONTROLLERS = ("lee_buss:paper", "lee_buss:tuned", "pure_impedance:paper")
VIDEO_SCENARIO = "paper/fig11"


def run_demo(out: Path, workers: int = 2, video: bool = True) -> None:
    from fti.evaluation import evaluate, resolve_controller, write_results
    from fti.leaderboard import markdown_table
    from fti.plots import plot_results
    from fti.suites import load_suite

    out.mkdir(parents=True, exist_ok=True)
    suite = load_suite("paper")
    results, paths = [], []
    for spec in DEMO_CONTROLLERS:
        res, traces = evaluate(spec, suite, workers=workers)
        path = write_results(res, traces, out / "results" / f"{spec.replace(':', '-')}__paper.json")
        results.append(res)
        paths.append(str(path))
    print(markdown_table(results))

    for path in plot_results(paths, out / "figures", max_scenarios=7):
        print(f"wrote {path}")
    if video:
        from fti.video import record_episode

        try:
            path = out / "lee_buss-tuned__paper_fig11.mp4"
            record_episode(VIDEO_SCENARIO, resolve_controller("lee_buss:tuned"), path)
            print(f"wrote {path}")
        except Exception as exc:  # no OpenGL: the figures still stand
            print(f"video skipped: MuJoCo could not render ({exc}); install libegl1 libegl-mesa0 libgl1 "
                  "and set MUJOCO_GL=egl")
