"""Run every command in README.md as a user of the installed package would: `make check-wheel` runs this with
the fresh venv of the built wheel, in a folder outside the checkout.

The commands are the README's fenced blocks tagged `shell` (one command a line; a line ending in a backslash
goes on, `#` starts a comment) and `python` (each block one script). Blocks tagged `text` are output or
layout, never run; a fenced block without a tag is an error, so a new block must say what it is.

The list below, REWRITES, is the one place that says where CI runs a README command differently, and why:
a checkout-only command skipped (None), or the same command with short-run flags where the README's full run
would take too long on CI's two cores. Every other command runs exactly as written, in README order and in one
working folder (a later command reads what an earlier one wrote). Any failure fails the check.

    python .ci/readme_commands.py README.md --bin VENV/bin --cwd DIR    # run them
    python .ci/readme_commands.py README.md --list                      # print what would run
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import time
from pathlib import Path

#: README command (as written, without its comment) -> what CI runs instead; None: not run from a wheel
REWRITES: dict[str, str | None] = {
    # the checkout's bootstrap targets: `make demo` is `fti demo` in the checkout's venv; `make test` is the
    # test suite of the checkout (CI runs it before this)
    "make demo": "fti demo --out runs/demo",
    "make test": None,
    # training: a few rollouts instead of the config's budget (30k decisions, 150k steps)
    "fti train --algo ppo --config residual_v1_ppo --seed 0":
        "fti train --algo ppo --config residual_v1_ppo --seed 0 --n-timesteps 1024 --no-progress",
    "python -m rl_zoo3.train --env FTI/GainTuning-v1 --gym-packages fti --conf-file agents.zoo_gain_v1_ppo":
        "python -m rl_zoo3.train --env FTI/GainTuning-v1 --gym-packages fti --conf-file agents.zoo_gain_v1_ppo -n 1024",
    # the `test` suite (36 scenarios x 2 seeds) as the `paper` suite (7 x 1): the same commands, a tenth the work
    "fti eval --policy residual_v1/seed{0,1,2,3,4} --method residual_v1 --suite test":
        "fti eval --policy residual_v1/seed{0,1,2,3,4} --method residual_v1 --suite paper",
    "fti eval seraji_colbaugh:tuned --methods residual_v1 gain_v1 --suite test --backend batched "
    "--out-dir runs/results/test":
        "fti eval seraji_colbaugh:tuned --methods residual_v1 gain_v1 --suite paper --backend batched "
        "--out-dir runs/results/test",
    "for i in 0 1 2 3; do fti eval lee_buss:tuned --suite test --shard $i/4 --jsonl s.$i.jsonl --executor ray; done":
        "for i in 0 1 2 3; do fti eval lee_buss:tuned --suite paper --shard $i/4 --jsonl s.$i.jsonl "
        "--executor ray --quiet || exit 1; done",
}

FENCE = re.compile(r"^```(\S*)\s*$")


def readme_blocks(text: str) -> list[tuple[str, str, int]]:
    """(language, body, line number of the opening fence) of every fenced block of the README."""
    blocks, lang, body, start = [], None, [], 0
    for n, line in enumerate(text.splitlines(), start=1):
        m = FENCE.match(line)
        if lang is None and m:
            lang, body, start = m.group(1), [], n
        elif lang is not None and line.strip() == "```":
            if lang not in ("shell", "python", "text"):
                raise ValueError(f"README line {start}: a fenced block is tagged {lang!r}; tag it shell (commands "
                                 "that run), python (a script that runs) or text (output, never run)")
            blocks.append((lang, "\n".join(body), start))
            lang = None
        elif lang is not None:
            body.append(line)
    if lang is not None:
        raise ValueError(f"README line {start}: a fenced block is never closed")
    return blocks


def shell_commands(body: str) -> list[str]:
    """The commands of a shell block: backslash continuations joined, comments and blank lines dropped."""
    commands, pending = [], ""
    for line in body.splitlines():
        line = pending + line.strip()
        if line.endswith("\\"):
            pending = line[:-1].rstrip() + " "
            continue
        pending = ""
        command = re.sub(r"(^|\s)#.*$", "", line).strip()  # a comment starts at a '#' after a space
        if command:
            commands.append(command)
    return commands


def readme_commands(text: str) -> list[tuple[str, str, str]]:
    """(kind, the README's text, what runs: None if skipped) of every command, in README order."""
    out = []
    for lang, body, _ in readme_blocks(text):
        if lang == "shell":
            out += [("shell", c, REWRITES.get(c, c)) for c in shell_commands(body)]
        elif lang == "python":
            out.append(("python", body, body))
    return out


def _children_cpu_s() -> float:
    """CPU seconds of the finished child processes so far (a shared machine's load distorts it less than wall time)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("readme")
    p.add_argument("--bin", help="the venv's bin folder (first on PATH: its fti and python run)")
    p.add_argument("--cwd", help="the working folder the commands run in (outside the checkout)")
    p.add_argument("--list", action="store_true", help="print the commands, run nothing")
    args = p.parse_args(argv)
    text = Path(args.readme).read_text()
    commands = readme_commands(text)
    stale = [c for c in REWRITES if c not in {readme for _, readme, _ in commands}]
    if stale:
        print(f"readme_commands: REWRITES names commands the README no longer has: {stale}", file=sys.stderr)
        return 1
    if args.list:
        for kind, readme, run in commands:
            shown = (readme if run is None else run) if kind == "shell" else readme.splitlines()[0] + " ..."
            print(f"{kind}: {shown}" + ("   [skipped]" if run is None else ""))
        return 0
    if not args.bin or not args.cwd:
        p.error("--bin and --cwd are needed to run the commands")
    env = {**os.environ, "PATH": f"{Path(args.bin).resolve()}{os.pathsep}{os.environ.get('PATH', '')}",
           "VIRTUAL_ENV": str(Path(args.bin).resolve().parent)}
    env.pop("PYTHONPATH", None)  # only the installed package, never a checkout on the path
    t_all = time.monotonic()
    for kind, readme, run in commands:
        if run is None:
            print(f"readme_commands: skipped (checkout only): {readme}", flush=True)
            continue
        shown = run if kind == "shell" else "python <<README's python block>>"
        print(f"readme_commands: $ {shown}", flush=True)
        t, cpu = time.monotonic(), _children_cpu_s()
        cmd = ["bash", "-c", run] if kind == "shell" else [str(Path(args.bin) / "python"), "-"]
        done = subprocess.run(cmd, cwd=args.cwd, env=env, input=None if kind == "shell" else run, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        if done.returncode != 0:
            print(done.stdout[-6000:], file=sys.stderr)
            print(f"readme_commands: FAILED (exit {done.returncode}): {shown}", file=sys.stderr)
            return 1
        print(f"readme_commands:   ok in {time.monotonic() - t:.0f} s ({_children_cpu_s() - cpu:.0f} CPU s)", flush=True)
    print(f"readme_commands: all {sum(run is not None for _, _, run in commands)} README commands ran "
          f"in {time.monotonic() - t_all:.0f} s ({_children_cpu_s():.0f} CPU s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
