"""SIGINT and SIGTERM end a run the same way: workers stopped, temporary files removed, earlier outputs intact,
one line on stderr and exit 130 / 143 (fti.stopping). The first tests stop real multi-process `fti eval` runs."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import short_scenario
from fti import stopping
from fti.cli_args import write_text_atomic
from fti.evaluation import evaluate, sidecar, write_results
from fti.suites import Suite

pytestmark = pytest.mark.skipif((os.cpu_count() or 1) < 2 or not Path("/proc/self/stat").exists(),
                                reason="needs 2 CPUs (--workers 2) and /proc")

# runs that would take a minute or more on 2 CPUs (the dev suite, 8 seeds: 162 episodes per controller)
CONTROLLERS = ["lee_buss:tuned", "pure_impedance:paper"]
SEEDS = ["--suite", "dev", "--seeds", *map(str, range(8))]
STOP_S = 8.0  # a stop takes a second or two; waiting for the jobs submitted would take far longer


def _fti() -> list[str]:
    script = Path(sys.executable).with_name("fti")
    return [str(script)] if script.exists() else [sys.executable, "-m", "fti.cli"]


def _stat(pid: int) -> tuple[int, str, int] | None:
    """(parent pid, state, start time) of a process from /proc, or None when it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rindex(")") + 2:].split()  # after "pid (name) "
    return int(fields[1]), fields[0], int(fields[19])


def _descendants(pid: int) -> dict[int, int]:
    """The processes under ``pid`` (children, their children, ...), pid -> start time."""
    parents = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and (st := _stat(int(entry.name))) is not None:
            parents[int(entry.name)] = st
    out, todo = {}, [pid]
    while todo:
        p = todo.pop()
        for child, (ppid, _, start) in parents.items():
            if ppid == p and child not in out:
                out[child] = start
                todo.append(child)
    return out


def _workers(pid: int) -> list[int]:
    """The worker processes under ``pid``: its descendants but multiprocessing's resource tracker."""
    out = []
    for p in _descendants(pid):
        try:
            if b"resource_tracker" not in Path(f"/proc/{p}/cmdline").read_bytes():
                out.append(p)
        except OSError:
            pass
    return out


def _alive(procs: dict[int, int]) -> list[int]:
    """Those of ``procs`` still running: the same pid and start time, not a zombie (exited, not yet reaped)."""
    return [p for p, start in procs.items() if (st := _stat(p)) is not None and st[2] == start and st[1] != "Z"]


def _stop_mid_run(cmd: list[str], sig: int, group: bool, cwd: Path, n_workers: int = 2):
    """Start ``cmd``, wait until it has ``n_workers`` child processes and runs them a moment, send ``sig`` to
    it (``group``: to its whole process group, as Ctrl-C in a terminal does); (exit code, stderr, seconds
    from the signal to the exit, the processes under it when the signal went, those still running after)."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    seen: dict[int, int] = {}
    try:
        deadline = time.monotonic() + 60
        while len(_workers(proc.pid)) < n_workers:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no worker processes after 60 s"
            time.sleep(0.05)
        time.sleep(0.5)  # the workers are at their episodes (or still starting: either must stop cleanly)
        assert proc.poll() is None, "the run ended before it could be stopped"
        seen = _descendants(proc.pid)
        t0 = time.monotonic()
        os.killpg(proc.pid, sig) if group else proc.send_signal(sig)
        out, err = proc.communicate(timeout=30)  # returns once every holder of its stderr (a worker) is gone
        stop_s = time.monotonic() - t0
        deadline = time.monotonic() + 10
        while _alive(seen) and time.monotonic() < deadline:
            time.sleep(0.1)
        return proc.returncode, err.decode(), stop_s, seen, _alive(seen)
    finally:  # whatever failed: leave nothing running
        for p in [proc.pid, *_alive(seen)]:
            try:
                os.kill(p, signal.SIGKILL)
            except ProcessLookupError:
                pass
        proc.wait()


def _files(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("backend, sig, group", [("pool", signal.SIGTERM, False), ("batched", signal.SIGINT, True),
                                                 ("batched", signal.SIGTERM, True)],
                         ids=["pool-SIGTERM", "batched-SIGINT-to-group", "batched-SIGTERM-to-group"])
def test_a_stopped_eval_leaves_no_worker_no_partial_file_and_the_old_results(tmp_path, backend, sig, group):
    out = tmp_path / "out"
    out.mkdir()
    for stem in ("lee_buss-tuned", "pure_impedance-paper"):  # a previous run's results, kept byte for byte
        for name in (f"{stem}.json", f"{stem}.episodes.csv", f"{stem}.traces.npz"):
            (out / name).write_bytes(b"previous " + name.encode() + os.urandom(64))
    before = _files(out)
    code, err, stop_s, seen, alive = _stop_mid_run(
        [*_fti(), "eval", *CONTROLLERS, *SEEDS, "--workers", "2", "--backend", backend,
         "--out-dir", str(out), "--force", "--quiet"], sig, group, tmp_path)
    name = signal.Signals(sig).name
    assert code == 128 + sig == (130 if sig == signal.SIGINT else 143)
    assert err.splitlines() == [f"fti eval: stopped by {name}"], err
    assert len(seen) >= 2 and alive == [], f"worker processes left running: {alive}"
    assert stop_s < STOP_S  # the workers were stopped, not awaited to the end of their jobs
    assert _files(out) == before  # no partial or temporary file, the old results untouched


def test_a_stopped_shard_keeps_whole_records_and_no_temporary_file(tmp_path):
    jsonl = tmp_path / "shard.jsonl"
    code, err, stop_s, seen, alive = _stop_mid_run(
        [*_fti(), "eval", CONTROLLERS[0], *SEEDS, "--workers", "2", "--shard", "0/1", "--jsonl",
         str(jsonl), "--quiet"], signal.SIGINT, True, tmp_path)
    assert code == 130 and err.splitlines() == ["fti eval: stopped by SIGINT"], err
    assert len(seen) >= 2 and alive == [] and stop_s < STOP_S
    lines = jsonl.read_text().splitlines()
    assert "plan" in json.loads(lines[0]) and all("record" in json.loads(line) for line in lines[1:])
    npz = sorted(p.name for p in jsonl.with_name("shard.jsonl.traces").iterdir())
    assert npz == sorted(f"{json.loads(line)['job']}.npz" for line in lines[1:])  # one per record, no .tmp


# ---------------------------------------------------------------- in this process: a stop while writing

@pytest.fixture
def stop_handled():
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signal handlers need the main thread")
    with stopping.handled():
        # the tests signal this very process: never without the handlers (SIGTERM would end pytest)
        assert all(signal.getsignal(s) is stopping._handler for s in stopping.SIGNALS)
        yield


@pytest.fixture(scope="module")
def results():
    suite = Suite(name="mini", version=1, scenarios=(short_scenario("paper/fig6", 0.3),), seeds=(0,))
    return evaluate("pure_impedance:paper", suite, progress=False)


def _previous(tmp_path: Path) -> tuple[Path, dict[str, bytes]]:
    path = tmp_path / "r.json"
    for p in (path, sidecar(path, "episodes.csv"), sidecar(path, "traces.npz")):
        p.write_bytes(b"previous " + p.name.encode())
    return path, _files(tmp_path)


def _stop_self(sig=signal.SIGTERM) -> None:
    os.kill(os.getpid(), sig)
    time.sleep(0.01)  # Python runs the handler at the next instruction: here, or on return


def test_a_stop_during_the_final_write_keeps_the_old_files_and_no_temporary(tmp_path, monkeypatch, results,
                                                                             stop_handled):
    path, before = _previous(tmp_path)
    real = np.savez_compressed

    def slow_savez(fh, **arrays):  # half of the traces written when the signal comes
        fh.write(b"x" * 100_000)
        _stop_self()
        real(fh, **arrays)

    monkeypatch.setattr(np, "savez_compressed", slow_savez)
    with pytest.raises(stopping.Stopped) as stop:
        write_results(*results, path)
    assert stop.value.signum == signal.SIGTERM and stopping.exit_code(stop.value) == 143
    assert _files(tmp_path) == before


@pytest.mark.parametrize("writer", ["results", "text"])
def test_a_stop_right_after_the_temporary_file_is_created_leaves_none(tmp_path, monkeypatch, results,
                                                                      stop_handled, writer):
    """The signal comes inside mkstemp, as it returns: between creating the file and any try block."""
    import tempfile

    path, before = _previous(tmp_path)
    real = tempfile.mkstemp

    def mkstemp(*args, **kwargs):
        made = real(*args, **kwargs)
        _stop_self()
        return made

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp)
    with pytest.raises(stopping.Stopped):
        write_results(*results, path) if writer == "results" else write_text_atomic(path, "new")
    after = _files(tmp_path)
    if writer == "results":  # stopped before any move: the old files
        assert after == before
    else:  # one short file: the stop waits for it, then no temporary file is left
        assert after == {**before, "r.json": b"new"}


def test_a_stop_during_the_moves_takes_effect_after_all_new_files_are_in_place(tmp_path, monkeypatch, results,
                                                                                stop_handled):
    path, before = _previous(tmp_path)
    real, calls = os.replace, []

    def replace(src, dst):
        if not calls:
            _stop_self(signal.SIGINT)
        calls.append(dst)
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(stopping.Stopped) as stop:
        write_results(*results, path)
    assert stop.value.signum == signal.SIGINT and len(calls) == 3
    after = _files(tmp_path)
    assert sorted(after) == sorted(before) and all(after[k] != before[k] for k in after)  # all three new
    assert json.loads(after["r.json"])["controller"] == "pure_impedance:paper"


def test_a_second_signal_while_stopping_is_ignored(stop_handled):
    with pytest.raises(stopping.Stopped) as stop:
        with stopping.deferred():
            _stop_self(signal.SIGINT)
            _stop_self(signal.SIGTERM)  # held as well: the first signal is the stop
    assert stop.value.signum == signal.SIGINT
    _stop_self(signal.SIGTERM)  # while that stop's cleanup runs: ignored, no second Stopped


def test_the_handlers_come_back_after_the_run():
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signal handlers need the main thread")
    before = [signal.getsignal(s) for s in stopping.SIGNALS]
    with stopping.handled():
        assert all(signal.getsignal(s) is not h for s, h in zip(stopping.SIGNALS, before))
    assert [signal.getsignal(s) for s in stopping.SIGNALS] == before


def test_a_stop_is_passed_on_to_a_child_command(tmp_path, stop_handled):
    """fti bench runs fti eval as child processes: they get the signal and stop their own workers."""
    ready, got = tmp_path / "ready", tmp_path / "got"
    child = (f"import pathlib, signal, sys, time\n"
             f"signal.signal(signal.SIGTERM, lambda *a: (pathlib.Path({str(got)!r}).write_text('TERM'), sys.exit(3)))\n"
             f"pathlib.Path({str(ready)!r}).touch()\n"
             f"time.sleep(60)\n")

    def stop_when_ready():
        while not ready.exists():
            time.sleep(0.02)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=stop_when_ready, daemon=True).start()
    t0 = time.monotonic()
    with pytest.raises(stopping.Stopped):
        stopping.run_command([sys.executable, "-c", child])
    assert got.read_text() == "TERM" and time.monotonic() - t0 < 30
