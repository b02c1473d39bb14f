"""The ``fti`` command line. ``fti --help`` lists the commands; each has ``--help``.

The harness's top: it may import every layer below (agents, baselines,
fti_env); each command imports what it needs when it runs, so ``fti --help``
stays fast.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering


def _controller_help() -> str:
    return "a controller 'name:preset' (see `fti controllers`) or 'policy:<ppo|sac|path>'"


def cmd_controllers(args) -> int:
    from baselines.registry import controller_names

    print("\n".join(controller_names()))
    return 0


def cmd_run(args) -> int:
    import gymnasium as gym

    from fti.evaluation import resolve_controller
    from fti.metrics import trace_metrics
    from fti.plots import plot_episode
    from fti.rollout import run_episode
    from fti.video import record_episode

    from fti import cli_args
    from fti_env.validation import ConfigError

    out = cli_args.output_folder("--out", args.out)
    cli_args.non_negative_int("--seed", args.seed)
    repeated = sorted({c for c in args.controller if args.controller.count(c) > 1})
    if repeated:
        raise ConfigError(f"--controller: each controller once, {repeated} repeated")
    # the figure and the videos: replaced freely (this command's job), but never the scenario file read
    scenario_file = [args.scenario] if args.scenario.endswith((".yaml", ".yml")) else []
    for name in [f"{_slug(args.scenario)}.png", *(f"{_slug(c)}.mp4" for c in args.controller if args.video)]:
        cli_args.output_file("--out", out / name, reads=scenario_file)
    traces = {}
    for spec in args.controller:
        if args.video:
            trace = record_episode(args.scenario, resolve_controller(spec), out / f"{_slug(spec)}.mp4", seed=args.seed)
        else:
            env = gym.make("FTI/ForceTracking-v0", scenario=args.scenario)
            trace = run_episode(env, resolve_controller(spec), seed=args.seed)
        traces[spec] = trace
        m = trace_metrics(trace, trace.spec)  # the scenario actually played (a family's draw)
        print(f"{spec:28s} on {trace.scenario}: " + ", ".join(f"{k}={_short(v)}" for k, v in m.items()))
    path = plot_episode(traces, out / f"{_slug(args.scenario)}.png")
    print(f"wrote {path}")
    return 0


def cmd_plant(args) -> int:
    from fti.plant_checks import report

    print(report())
    return 0


def cmd_bench(args) -> int:
    from fti import cli_args
    from fti.bench import format_report, measure

    if args.json and args.json != "-":  # bare --json prints instead of writing
        cli_args.output_file("--json", args.json, suffix=".json")
    r = measure(args.scenario, n_steps=args.steps, repeats=args.repeats, num_envs=args.num_envs,
                nthread=args.threads)
    if args.json == "-":  # bare --json: the one JSON object on stdout
        print(json.dumps(r))
        return 0
    print(format_report(r))
    if args.json:
        Path(args.json).write_text(json.dumps(r, indent=1))
    return 0


def cmd_eval(args) -> int:
    from fti.evaluation import evaluate, write_results
    from fti.leaderboard import markdown_table
    from fti.suites import Suite, load_suite
    from fti_env.scenario import Scenario
    from fti_env.scenario_catalog import load_scenario
    from fti_env.validation import ConfigError

    from fti import cli_args
    from fti.evaluation import sidecar

    if args.policy and args.controller:
        raise ConfigError("give either a controller or --policy, not both")
    if args.scenario and args.suite:
        raise ConfigError("give either --suite or --scenario, not both")
    seeds = cli_args.seeds("--seeds", args.seeds)
    if args.workers is None:  # the batched plant's physics threads default to every CPU
        args.workers = (os.cpu_count() or 1) if args.backend == "batched" else 1
    workers = cli_args.workers("--workers", args.workers)
    if args.scenario:
        cli_args.distinct_paths("--scenario", args.scenario)
    several = len(args.controller) > 1 or bool(args.methods)
    args.controller = args.controller if several else (args.controller[0] if args.controller else None)
    if args.no_normalize and not args.policy:
        raise ConfigError("--no-normalize: applies to learned policies; give them with --policy")
    if args.policy or args.methods:  # learned policies run on stable-baselines3: the rl extra
        from agents.extras import require_rl

        require_rl("--policy" if args.policy else "--methods")
    if args.policy:
        from agents.policy_controller import policy_files

        models = [str(policy_files(p)[0].resolve()) for p in args.policy]
        repeated = sorted({p for p, m in zip(args.policy, models) if models.count(m) > 1})
        if repeated:
            raise ConfigError(f"--policy: each training run once; {repeated} name the same model")
    prefix = "policy_raw" if args.no_normalize else "policy"
    if several:
        specs = list(args.controller)
    else:
        specs = [f"{prefix}:{p}" for p in args.policy] if args.policy else ([args.controller] if args.controller else [])
    if not specs and not several:
        raise ConfigError("give a controller (e.g. lee_buss:tuned), --policy ppo or --methods FOLDER")
    if len(specs) > 1 and not args.method and not several:
        raise ConfigError(f"--method: several policies ({len(specs)}) are the training runs of one method; "
                          "name it, e.g. --method ppo")
    if args.method and len(specs) == 1 and not several:
        raise ConfigError("--method: labels a method of several training runs; give them all with --policy")
    if args.scenario:
        scs = [load_scenario(p) for p in args.scenario]
        bad = [p for p, s in zip(args.scenario, scs) if not isinstance(s, Scenario)]
        if bad:
            raise ConfigError(f"--scenario: {bad} are scenario families; give concrete scenario files")
        suite = Suite(name="custom:" + ",".join(s.name for s in scs), version=1, scenarios=tuple(scs),
                      seeds=tuple(seeds or [0]))
    else:
        suite = load_suite(args.suite or "paper")
    reads = _eval_reads(args, specs)
    if several:
        return _eval_each(args, suite, seeds, workers, reads)
    controller = specs if len(specs) > 1 else specs[0]
    if args.shard is not None or args.jsonl is not None:  # one shard into its JSONL (fti.sweep), no results
        from fti.evaluation import plan_jobs
        from fti.sweep import Plan, parse_shard, run_shard

        if args.shard is None or args.jsonl is None:
            raise ConfigError("--shard i/n and --jsonl PATH go together")
        parse_shard(args.shard)
        # the JSONL is appended to (and read back to resume) by design: it only must not be another input
        cli_args.output_file("--jsonl", args.jsonl, reads=reads)
        runs, used_seeds = plan_jobs(controller, suite, seeds, args.method)[:2]
        plan = Plan(runs=tuple(runs), label=args.method, suite=suite, seeds=tuple(used_seeds))
        n = run_shard(plan, args.jsonl, args.shard, executor=args.executor, workers=workers,
                      traces=not args.no_traces, progress=not args.quiet)
        print(f"shard {args.shard}: {n} episodes run now, all in {args.jsonl}; merge the shards with `fti merge`")
        return 0
    if args.executor != "local":
        raise ConfigError("--executor: runs shards (--shard i/n --jsonl PATH); merge them with `fti merge`")
    if args.out and args.out_dir:
        raise ConfigError("give either --out or --out-dir, not both")
    name = _slug(args.method or specs[0])
    out = Path(args.out or (Path(args.out_dir) / f"{name}.json" if args.out_dir else
                            f"runs/results/{name}__{_slug(suite.name)}.json"))
    flag = "--out-dir" if args.out_dir else "--out"
    companions = [sidecar(out, "traces.npz"), sidecar(out, "episodes.csv")]
    cli_args.output_file(flag, out, suffix=".json", companions=companions, reads=reads,
                         force=args.force and bool(args.out or args.out_dir))  # shipped data: explicit paths only
    cli_args.replaceable(flag, [out, *companions], args.force)
    results, traces = evaluate(controller, suite, seeds=seeds,
                               workers=workers, progress=not args.quiet, label=args.method,
                               backend=args.backend)
    write_results(results, None if args.no_traces else traces, out)
    print(markdown_table([results]))
    print(f"wrote {out}")
    return 0


def _eval_reads(args, specs: list[str]) -> list[Path]:
    """The files ``fti eval`` reads (its outputs must be none of them): the suite's YAML and the
    scenario files it lists by path, the --scenario files, and each learned policy's model, statistics
    and run record (of --policy, of 'policy:' controllers and of every --methods run)."""
    from agents.policy_controller import method_runs, policy_files
    from fti.evaluation import POLICY_PREFIXES
    from fti.suites import SUITE_DIR
    from fti_env.config_files import read_yaml

    def is_yaml(entry) -> bool:
        return isinstance(entry, str) and entry.endswith((".yaml", ".yml"))

    reads = [Path(p) for p in args.scenario or [] if is_yaml(p)]
    if not args.scenario:
        spec = args.suite or "paper"
        suite_file = Path(spec) if is_yaml(spec) else SUITE_DIR / f"{spec}.yaml"
        entries = read_yaml(suite_file).get("scenarios")  # read and checked by load_suite already
        reads += [suite_file, *(Path(e) for e in entries if is_yaml(e))]
    policies = [spec.split(":", 1)[1] for spec in specs if spec.split(":", 1)[0] in POLICY_PREFIXES]
    policies += [str(run) for folder in args.methods or [] for run in method_runs(folder)]
    for policy in policies:
        model, statistics, _ = policy_files(policy)
        reads += [model, statistics, statistics.with_name("config.yml")]
    return reads


def _eval_each(args, suite, seeds, workers, reads) -> int:
    """``fti eval A B ... --methods M ...``: each controller and each method its own results (as ``fti eval A``,
    ``fti eval --policy M/seed* --method M``), their episodes run together (on the batched backend, one batch)."""
    from agents.policy_controller import method_runs
    from fti.evaluation import evaluate_each, sidecar, write_results
    from fti.leaderboard import markdown_table
    from fti_env.validation import ConfigError

    from fti import cli_args

    given = [k for k in ("policy", "method", "shard", "jsonl", "out") if getattr(args, k)]
    if given:
        raise ConfigError(f"several controllers or --methods: each gets its own results in --out-dir; without "
                          f"{['--' + k for k in given]} (a learned policy is the controller 'policy:<name>', "
                          "a method of training runs is --methods FOLDER)")
    repeated = sorted({c for c in args.controller if args.controller.count(c) > 1})
    if repeated:
        raise ConfigError(f"controller: each once, {repeated} repeated")
    methods = [(Path(m).resolve().name, [f"policy:{run}" for run in method_runs(m)]) for m in args.methods or []]
    names = [name for name, _ in methods]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ConfigError(f"--methods: a method is named by its folder; {repeated} named twice")
    force = args.force and bool(args.out_dir)  # into shipped data: an explicit --out-dir only
    folder = cli_args.output_folder("--out-dir", args.out_dir or "runs/results", force=force)
    stems = [_slug(c) for c in args.controller] + [f"method-{_slug(n)}" for n in names]
    outs = [folder / (f"{stem}.json" if args.out_dir else f"{stem}__{_slug(suite.name)}.json") for stem in stems]
    for out in outs:
        companions = [sidecar(out, "traces.npz"), sidecar(out, "episodes.csv")]
        cli_args.output_file("--out-dir", out, suffix=".json", companions=companions, reads=reads, force=force)
        cli_args.replaceable("--out-dir", [out, *companions], args.force)
    done = evaluate_each([*args.controller, *methods], suite, seeds=seeds, workers=workers,
                         progress=not args.quiet, backend=args.backend)
    for (results, traces), out in zip(done, outs):
        write_results(results, None if args.no_traces else traces, out)
    print(markdown_table([r for r, _ in done]))
    print(f"wrote {len(outs)} results files in {folder}")
    return 0


def cmd_merge(args) -> int:
    """Score finished shards (``fti eval ... --shard i/n --jsonl F``) into one results file: the results an
    unsharded ``fti eval`` of the same plan writes, but for when and where it ran."""
    from fti import cli_args
    from fti.evaluation import evaluate, sidecar, write_results
    from fti.leaderboard import markdown_table
    from fti.sweep import merged_runner, read_plan

    out = Path(args.out)
    companions = [sidecar(out, "traces.npz"), sidecar(out, "episodes.csv")]
    cli_args.output_file("--out", out, suffix=".json", companions=companions, reads=args.shards, force=args.force)
    cli_args.replaceable("--out", [out, *companions], args.force)
    plan = read_plan(args.shards)
    results, traces = evaluate(plan.controller, plan.suite, seeds=list(plan.seeds), progress=False,
                               label=plan.label, runner=merged_runner(args.shards))
    write_results(results, None if args.no_traces else traces, out)
    print(markdown_table([results]))
    print(f"wrote {out} ({len(args.shards)} shards)")
    return 0


LEADERBOARD_HEADER = """# fti leaderboard

Produced by `make leaderboard` (`fti eval` of every baseline and shipped policy on each suite, of every
trained method, all its training seeds, on each suite, then `fti leaderboard`); definitions in
[docs/benchmark.md](docs/benchmark.md). Per episode, score =
100 (1 - RMS(f - f_d) / RMS(f_d)) over the whole episode: **100 = zero force error, 0 = applies no force**,
floor -100, a failed episode at the floor. Ranked by the mean over scenarios of the seed-mean score with a
95% bootstrap CI (rliable's stratified bootstrap, crossed: the scenarios resampled and, for a learned
method, its training runs as whole runs); `failed` is the mean over scenarios of each scenario's
fraction of failed episodes, with a Wilson 95% CI over the scenarios as units; IQM (secondary) is over the scenario means. Scenarios without sensor noise run once.
`vs` the suite's best classical law (the best-ranked fixed controller): the paired mean score difference
by scenario with its 95% CI, *tied* when the CI contains 0, and P(better), rliable's probability of
improvement, with its CI; under each table the suite's minimum detectable difference (95%, 80% power) and
its performance profile. Metric
columns: mean over scenarios of the seed-mean, "(k n/a)" = k episodes without a value. Results are ranked
together only when their suite content hash (scenarios, seeds, score and metric versions) agrees.

"""


def cmd_leaderboard(args) -> int:
    from fti.leaderboard import read_results, render
    from fti.submissions import results_in
    from fti_env.validation import ConfigError

    from fti import cli_args

    files = [Path(p) for p in args.results]
    paths = [q for p in files for q in results_in(p)]  # a folder's *.json; a submission folder's listed files
    if args.out:  # replacing an earlier board is this command's job; replacing one of its inputs never
        cli_args.output_file("--out", args.out, reads=paths)
    if not paths:
        raise ConfigError(f"results: no results JSON files in {[str(p) for p in files]}")
    results = [read_results(p) for p in paths]
    if args.format != "md":  # CSV, JSON or the web page (fti.leaderboard_page)
        from fti.leaderboard_page import render_format

        page = render_format(results, args.format)
        if args.out:
            cli_args.write_text_atomic(Path(args.out), page)
            print(f"wrote {args.out}")
        else:
            print(page, end="")
        return 0
    # each suite's performance-profile figure beside the Markdown, linked from it
    from fti.leaderboard import write_profiles

    text = render(results, write_profiles(results, args.out) if args.out else None)
    print(text)
    if args.out:
        cli_args.write_text_atomic(Path(args.out), LEADERBOARD_HEADER + text)
        print(f"wrote {args.out}")
    return 0


def cmd_compare(args) -> int:
    from fti.leaderboard import paired_comparison, read_results

    r = paired_comparison(read_results(args.a), read_results(args.b))
    print(f"{r['a']} - {r['b']} on {r['suite']} (hash {r['suite_hash']}), paired over {r['n_scenarios']} "
          f"scenarios: mean score difference {r['mean_difference']:+.2f} [95% CI {r['ci_low']:+.2f}, "
          f"{r['ci_high']:+.2f}]; probability of improvement P({r['a']} > {r['b']}) = "
          f"{r['probability_of_improvement']:.2f} [95% CI {r['poi_ci_low']:.2f}, {r['poi_ci_high']:.2f}]; "
          f"{r['a']} better on {r['a_better']} scenarios, worse on {r['b_better']}, ties {r['ties']}")
    return 0


def cmd_reproduce(args) -> int:
    """Re-run a sample of a results file's episodes and compare them with the file (fti.reproduce)."""
    from fti import cli_args
    from fti.reproduce import check_count_flag, format_report, reproduce

    check_count_flag("--episodes", args.episodes)
    cli_args.non_negative_int("--seed", args.seed)
    cli_args.workers("--workers", args.workers)
    report = reproduce(args.results, args.episodes, seed=args.seed, suite_file=args.suite, workers=args.workers)
    print(format_report(report))
    return report.exit_code


def cmd_validate(args) -> int:
    """Check results files or submission folders; optionally re-run a sample of each (fti.reproduce)."""
    from fti import cli_args
    from fti.reproduce import validate

    cli_args.non_negative_int("--seed", args.seed)
    cli_args.workers("--workers", args.workers)
    return validate(args.paths, reproduce_k=args.reproduce, seed=args.seed, suite_file=args.suite,
                    workers=args.workers)


def cmd_plot(args) -> int:
    from fti import cli_args
    from fti.plots import plot_results

    cli_args.output_folder("--out", args.out)
    cli_args.positive_int("--max-scenarios", args.max_scenarios)
    for path in plot_results(args.results, Path(args.out), args.max_scenarios):
        print(f"wrote {path}")
    return 0


def cmd_suite(args) -> int:
    from fti import cli_args
    from fti.suites import build_suite, write_suite

    cli_args.non_negative_int("--seed", args.seed)
    cli_args.seeds("--seeds", args.seeds)
    cli_args.positive_int("--n", args.n)
    cli_args.positive_int("--version", args.version)
    # by default under runs/suites/; the shipped suites are replaced only by an explicit --out with --force
    family_file = [args.family] if args.family.endswith((".yaml", ".yml")) else []
    path = cli_args.output_file("--out", Path(args.out) if args.out else
                                Path("runs") / "suites" / f"{_slug(args.name)}.yaml", suffix=".yaml",
                                reads=family_file, force=args.force and args.out is not None)
    cli_args.replaceable("--out", [path], args.force)
    cfg = build_suite(args.name, args.family, args.n, args.seed, args.seeds, args.version, args.description)
    path = write_suite(cfg, path)
    print(f"wrote {path} ({args.n} scenarios; {cfg['generated_by']})")
    return 0


def cmd_tune(args) -> int:
    from fti import cli_args
    from fti.tuning import tune

    cli_args.workers("--workers", args.workers)
    cli_args.non_negative_int("--seed", args.seed)
    cli_args.non_negative_int("--refine-rounds", args.refine_rounds)
    for flag in ("n_scenarios", "n_candidates", "n_refine"):
        cli_args.positive_int("--" + flag.replace("_", "-"), getattr(args, flag))
    # by default under runs/tuned/; the shipped :tuned presets are replaced only by an explicit --out-dir
    # with --force (`make tune`)
    force = args.force and args.out_dir is not None
    out_dir = cli_args.output_folder("--out-dir", args.out_dir or Path("runs") / "tuned", force=force)
    for name in args.controller:
        path = cli_args.output_file("--out-dir", out_dir / f"{name}.yaml", force=force)
        cli_args.replaceable("--out-dir", [path], args.force)
    for name in args.controller:
        rec = tune(name, n_scenarios=args.n_scenarios, n_candidates=args.n_candidates,
                   refine_rounds=args.refine_rounds, n_refine=args.n_refine, seed=args.seed, workers=args.workers,
                   out_dir=out_dir)
        print(f"{name}: score {rec['score']['mean']:.1f} (default preset "
              f"{rec['default_preset_score']['mean']:.1f}); gains {rec['gains']}")
    return 0


def cmd_demo(args) -> int:
    from fti import cli_args
    from fti.demo import run_demo

    cli_args.workers("--workers", args.workers)
    cli_args.output_folder("--out", args.out)
    run_demo(Path(args.out), workers=args.workers, video=not args.no_video)
    return 0


def cmd_train(args) -> int:
    from fti import cli_args
    from fti.training import train_from_cli

    from agents.extras import TRAIN_PACKAGES, require_rl

    require_rl("training", TRAIN_PACKAGES)
    cli_args.non_negative_int("--seed", args.seed)
    if args.n_timesteps is not None:
        cli_args.positive_int("--n-timesteps", args.n_timesteps)
    return train_from_cli(args)


def _slug(s: str) -> str:
    from fti.cli_args import slug

    return slug(s)


def _short(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


#: the rules every command's outputs follow (fti.cli_args), shown by ``fti --help``
OUTPUT_RULES = ("Outputs: a command never writes over a file it reads (by any name: symlinks and hard links "
                "count), never writes into the shipped data (the package's configs/ and its code) unless the "
                "path is given explicitly with --force (eval, merge, suite build, tune), and replaces an "
                "existing output only with --force, except where replacing is its job (leaderboard --out, "
                "bench --json, demo, run, plot). Defaults lie under runs/. A refused output is one line on "
                "stderr and exit code 2, before any work.")


def _force_help(what: str) -> str:
    return f"replace existing {what}"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="fti", description="Force-tracking benchmark: a 7-DoF MuJoCo arm on walls "
                                "of unknown stiffness and shape (Lee & Buss 2008 baseline).",
                                epilog=f"{OUTPUT_RULES} {STOP_RULES}")
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("controllers", help="list controller names")
    s.set_defaults(func=cmd_controllers)

    s = sub.add_parser("run", help="run controllers on one scenario, plot (and record a video)")
    s.add_argument("scenario", help="scenario name (paper/fig6), YAML path, or family")
    s.add_argument("--controller", nargs="+", default=["lee_buss:tuned"], help=_controller_help())
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--out", default="runs/run")
    s.add_argument("--video", action="store_true", help="also write an MP4 per controller (needs EGL)")
    s.set_defaults(func=cmd_run)

    s = sub.add_parser("plant", help="measured plant figures: free-space tracking error, static press errors")
    s.set_defaults(func=cmd_plant)

    s = sub.add_parser("bench", help="env control steps/s vs raw mj_step rate")
    s.add_argument("--scenario", default="paper/fig6")
    s.add_argument("--steps", type=int, default=2000)
    s.add_argument("--repeats", type=int, default=7)
    s.add_argument("--json", nargs="?", const="-", metavar="PATH",
                   help="print the measurements as one JSON object (or, with PATH, write them there too)")
    s.add_argument("--num-envs", type=int, nargs="+", default=[1, 8, 32, 128, 512, 1024],
                   help="sub-env counts of the vector env to time")
    s.add_argument("--threads", type=int, default=None, help="physics threads of the vector env [CPU count]")
    s.set_defaults(func=cmd_bench)

    s = sub.add_parser("eval", help="evaluate a controller or policy on a suite; write results JSON")
    s.add_argument("controller", nargs="*", help=_controller_help() + "; several: each its own results "
                   "(in --out-dir), their episodes run together")
    s.add_argument("--policy", nargs="+", help="a learned policy: ppo, sac (shipped pretrained), <method>/seed<k> "
                   "(a shipped training run), a run directory or a policy .zip; several = the training runs of one "
                   "method (with --method); needs the rl extra")
    s.add_argument("--method", help="the name of a method evaluated as all its training runs (--policy A B ...)")
    s.add_argument("--methods", nargs="+", metavar="METHOD",
                   help="trained methods, each a shipped method's name (residual_v1, gain_v1, ...: its runs in "
                   "agents/trained/) or a folder of training runs seed<k>/: each evaluated as --policy "
                   "FOLDER/seed* --method <name>, into method-<name>.json in --out-dir, their episodes run together "
                   "with the controllers given; needs the rl extra")
    s.add_argument("--no-normalize", action="store_true",
                   help="run the --policy models without VecNormalize statistics (models trained without them)")
    s.add_argument("--suite", help="paper [default], dev, test, or a suite YAML path")
    s.add_argument("--scenario", nargs="+", help="scenario YAML files (instead of --suite)")
    s.add_argument("--seeds", type=int, nargs="+", help="env seeds (default: the suite's)")
    s.add_argument("--workers", type=int, default=None, help="CPUs: pool: episodes in parallel (local process "
                   "pool) [1]; batched: the batched plant's physics threads [CPU count]")
    s.add_argument("--backend", default="pool", help="pool: episode by episode (--workers processes); "
                   "batched: many episodes at once on the batched plant (same results)")
    s.add_argument("--shard", help="i/n: run only jobs j with j %% n == i, into --jsonl (resumable; fti.sweep)")
    s.add_argument("--jsonl", help="the shard's per-episode JSON lines (appended as episodes finish)")
    s.add_argument("--executor", default="local", help="local or ray (RAY_ADDRESS, else a local Ray) for --shard")
    s.add_argument("--no-traces", action="store_true", help="keep no per-episode traces (no .traces NPZ)")
    s.add_argument("--out", help="results JSON path (default runs/results/<controller>__<suite>.json)")
    s.add_argument("--out-dir", help="several controllers: the folder of their results, <controller>.json each "
                   "(default runs/results/<controller>__<suite>.json)")
    s.add_argument("--force", action="store_true", help=_force_help("results files (and their traces and "
                   "episodes tables)"))
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=cmd_eval)

    s = sub.add_parser("merge", help="score finished shards' JSONL files (fti eval --shard) into one results file")
    s.add_argument("shards", nargs="+", metavar="JSONL", help="every shard's JSONL (each holds the plan)")
    s.add_argument("--out", required=True, help="results JSON path (never one of the shards)")
    s.add_argument("--no-traces", action="store_true", help="keep no per-episode traces (no .traces NPZ)")
    s.add_argument("--force", action="store_true", help=_force_help("results file (and its traces and episodes "
                   "table)"))
    s.set_defaults(func=cmd_merge)

    s = sub.add_parser("leaderboard", help="rank results files; write LEADERBOARD.md")
    s.add_argument("results", nargs="+", help="results JSON files or folders of them")
    s.add_argument("--out", help="write the Markdown here (e.g. LEADERBOARD.md); an existing board there is "
                   "replaced (this command's job), never one of the results files read or the shipped data")
    s.add_argument("--format", choices=("md", "csv", "json", "html"), default="md",
                   help="md: the Markdown tables (default); csv, json (strict, null for a missing value); html: "
                   "one self-contained page, a tab per suite, sortable, with the force traces by scenario")
    s.set_defaults(func=cmd_leaderboard)

    s = sub.add_parser("compare", help="two results files of one suite: paired score difference by scenario and "
                       "the probability of improvement")
    s.add_argument("a")
    s.add_argument("b")
    s.set_defaults(func=cmd_compare)

    s = sub.add_parser("reproduce", help="re-run a sample of a results file's episodes; report each difference "
                       "(exit 0 within tolerance, 1 beyond it, 2 bad input)")
    s.add_argument("results", help="a results JSON (fti eval); it must pass `fti validate` first")
    s.add_argument("--episodes", metavar="K", help="how many episodes to re-run, drawn reproducibly by --seed, "
                   "or 'all' [5, or every episode of a smaller file]")
    s.add_argument("--seed", type=int, default=0, help="the seed that draws the sample [0]")
    s.add_argument("--suite", help="the suite YAML the file was run on, for a suite that is not shipped")
    s.add_argument("--workers", type=int, default=1, help="episodes in parallel (local process pool) [1]")
    s.set_defaults(func=cmd_reproduce)

    s = sub.add_parser("validate", help="check results files or submission folders (schema and recomputation), "
                       "optionally re-run a sample (exit 0 valid, 1 a re-run differs, 2 invalid)")
    s.add_argument("paths", nargs="+", metavar="RESULTS", help="results JSON files or submission folders "
                   "(submissions/<name>/, docs/submitting.md)")
    s.add_argument("--reproduce", metavar="K", help="also re-run K episodes of each file (as `fti reproduce "
                   "--episodes K`), or 'all'")
    s.add_argument("--seed", type=int, default=0, help="the seed that draws the re-run sample [0]")
    s.add_argument("--suite", help="the suite YAML of files whose suite is not shipped (for --reproduce)")
    s.add_argument("--workers", type=int, default=1, help="re-run episodes in parallel (local process pool) [1]")
    s.set_defaults(func=cmd_validate)

    s = sub.add_parser("plot", help="force/position/stiffness traces and a metric chart from results files")
    s.add_argument("results", nargs="+")
    s.add_argument("--out", default="runs/plots")
    s.add_argument("--max-scenarios", type=int, default=12)
    s.set_defaults(func=cmd_plot)

    s = sub.add_parser("suite", help="`fti suite build NAME --family F --seed S`: draw a suite from a family")
    s.add_argument("action", choices=["build"])
    s.add_argument("name")
    s.add_argument("--family", required=True)
    s.add_argument("--n", type=int, default=36)
    s.add_argument("--seed", type=int, required=True)
    s.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    s.add_argument("--version", type=int, default=1)
    s.add_argument("--description", default="")
    s.add_argument("--out", help="suite YAML path [runs/suites/<name>.yaml under the working directory; use it "
                   "with --suite PATH]")
    s.add_argument("--force", action="store_true", help=_force_help("suite file") + "; with an explicit --out, "
                   "write a shipped suite (configs/suites/<name>.yaml)")
    s.set_defaults(func=cmd_suite)

    s = sub.add_parser("tune", help="search a controller's gains on random/train; writes <out-dir>/<name>.yaml")
    s.add_argument("controller", nargs="+")
    s.add_argument("--n-scenarios", type=int, default=16)
    s.add_argument("--n-candidates", type=int, default=40)
    s.add_argument("--refine-rounds", type=int, default=2)
    s.add_argument("--n-refine", type=int, default=12)
    s.add_argument("--seed", type=int, default=42)
    s.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    s.add_argument("--out-dir", help="folder for the presets, under the working directory [runs/tuned]; the "
                   "shipped :tuned presets are configs/tuned (with --force)")
    s.add_argument("--force", action="store_true", help=_force_help("presets <out-dir>/<name>.yaml") + "; with an "
                   "explicit --out-dir, write the shipped presets (`make tune`: --out-dir configs/tuned --force)")
    s.set_defaults(func=cmd_tune)

    s = sub.add_parser("demo", help="the main job: paper suite with the reference laws, figures and a video")
    s.add_argument("--out", default="runs/demo")
    s.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    s.add_argument("--no-video", action="store_true")
    s.set_defaults(func=cmd_demo)

    s = sub.add_parser("train", help="train an RL agent (stable-baselines3; needs the rl extra)")
    s.add_argument("--algo", required=True, choices=["ppo", "sac"])
    s.add_argument("--config", help="RL-Zoo-style YAML: a shipped config's name (residual_v1_ppo: "
                   "configs/agents/residual_v1_ppo.yml) or a path [the shipped <algo>]")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--n-timesteps", type=int, help="override the config's n_timesteps")
    s.add_argument("--run-dir", help="default runs/<algo>/seed<seed>")
    s.add_argument("--resume", action="store_true", help="continue from the run's last checkpoint")
    s.add_argument("--no-progress", action="store_true")
    s.add_argument("--track", action="store_true", help="mirror the run to Weights & Biases (needs wandb)")
    s.set_defaults(func=cmd_train)
    return p


#: how a stop ends a run (fti.stopping), shown by ``fti --help``
STOP_RULES = ("Exit status: 0 done; 2 a refused input or output, or a file error (one line on stderr); 130 "
              "stopped by SIGINT (Ctrl-C), 143 stopped by SIGTERM. Both signals stop a run the same way: its "
              "worker processes are stopped, its temporary files removed, the outputs it had not finished "
              "writing left as they were before (a shard's JSONL keeps the episodes it finished), and one "
              "line on stderr says which signal stopped it.")


def main(argv: list[str] | None = None) -> int:
    from fti import stopping

    command = "fti"
    with stopping.handled():  # SIGTERM raises in this process as Ctrl-C does, from the first import on
        try:
            from fti_env.validation import ConfigError

            import fti  # noqa: F401  (registers every env id)

            args = build_parser().parse_args(argv)
            command = f"fti {args.command}"
            try:
                return args.func(args)
            except ConfigError as exc:
                print(f"{command}: error: {exc}", file=sys.stderr)
                return 2
            except OSError as exc:  # a file or folder the checks could not foresee (disk full, removed meanwhile)
                print(f"{command}: error: {exc}", file=sys.stderr)
                return 2
        except KeyboardInterrupt as exc:  # Ctrl-C, or SIGINT / SIGTERM as fti.stopping.Stopped
            print(f"{command}: stopped by {stopping.signal_name(exc)}", file=sys.stderr)
            return stopping.exit_code(exc)


if __name__ == "__main__":
    sys.exit(main())
