"""Stopping a run cleanly on SIGINT (Ctrl-C) or SIGTERM (``kill``, a job scheduler, ``timeout``).

Both signals end a run the same way. :func:`handled` (installed by ``fti``'s ``main``) turns
either one into :class:`Stopped` in the main process, a ``KeyboardInterrupt`` carrying the signal,
so the code on the way out runs as for Ctrl-C: every ``finally`` and ``except BaseException``
removes its temporary files, and :class:`WorkerPool` stops its worker processes instead of
waiting for their jobs. ``main`` then prints one line and exits with :func:`exit_code`
(128 + the signal's number: 130 for SIGINT, 143 for SIGTERM, the shell's convention).

Worker processes never handle a stop themselves: SIGINT is blocked in them from their birth
(Ctrl-C in a terminal reaches every process of the group; the main one alone acts on it), and
SIGTERM ends them at once, without a traceback (the main process sends it when it stops).

:func:`deferred` holds a stop until a block ends: for the steps that must not be cut in
the middle (a temporary file created and recorded for cleanup, several files moved into place).
"""

from __future__ import annotations

import os
import signal
import subprocess
import threading
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager

SIGNALS = (signal.SIGINT, signal.SIGTERM)

_owner: int | None = None  # the process whose handlers are installed (a forked worker inherits them)
_signum: int | None = None  # the stop signal received, if any
_raised = False  # whether Stopped has been raised for it
_held = 0  # how many deferred() blocks are open


class Stopped(KeyboardInterrupt):
    """A stop by ``signum`` (SIGINT or SIGTERM), raised in the main process."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _signal_of(exc: BaseException) -> int:
    # the signal received, where a library re-raised the stop as a bare KeyboardInterrupt (ray.wait does);
    # a KeyboardInterrupt with no signal behind it is SIGINT's
    return getattr(exc, "signum", None) or _signum or signal.SIGINT


def exit_code(exc: BaseException) -> int:
    """The exit status of a run ended by ``exc``: 128 + the signal's number (130 SIGINT, 143 SIGTERM)."""
    return 128 + _signal_of(exc)


def signal_name(exc: BaseException) -> str:
    return signal.Signals(_signal_of(exc)).name


def _raise_stop() -> None:
    global _raised
    _raised = True
    raise Stopped(_signum)


def _handler(signum, frame) -> None:
    global _signum
    if os.getpid() != _owner:  # a forked worker: end by the signal itself, quietly; the main process cleans up
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)
        return
    if _signum is not None:  # a stop is already under way: let its cleanup finish
        return
    _signum = signum
    if _held == 0:
        _raise_stop()


@contextmanager
def handled():
    """SIGINT and SIGTERM raise :class:`Stopped` inside the block (the previous handlers come back after it).
    Inside another ``handled()`` block, or outside the main thread (where Python cannot install handlers),
    the block runs as it is."""
    global _owner, _signum, _raised
    if threading.current_thread() is not threading.main_thread() or _owner == os.getpid():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _owner, _signum, _raised = os.getpid(), None, False
    for s in SIGNALS:
        signal.signal(s, _handler)
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        _owner, _signum, _raised = None, None, False


def reclaim() -> None:
    """Inside :func:`handled`: install its handlers again where a library replaced them (``ray.init`` does)."""
    if _owner == os.getpid():
        for s in SIGNALS:
            signal.signal(s, _handler)


@contextmanager
def deferred():
    """A stop that arrives inside the block takes effect (raises :class:`Stopped`) when the block ends."""
    global _held
    _held += 1
    try:
        yield
    finally:
        _held -= 1
        if _held == 0 and _signum is not None and not _raised and os.getpid() == _owner:
            _raise_stop()


@contextmanager
def _sigint_blocked():
    """SIGINT blocked in this thread: a process or thread started inside is born with it blocked."""
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


class WorkerPool(ProcessPoolExecutor):
    """A ``ProcessPoolExecutor`` that a stop ends at once: its workers are born with SIGINT blocked, and
    leaving its ``with`` block by an exception (a stop, or a failed job) terminates and joins them
    (:meth:`stop`) where ``ProcessPoolExecutor`` would wait for every job submitted."""

    def submit(self, fn, /, *args, **kwargs):
        with _sigint_blocked():  # the pool starts its workers (and its manager thread) in submit
            return super().submit(fn, *args, **kwargs)

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.stop()
            return False
        return super().__exit__(exc_type, exc, tb)

    def stop(self, timeout_s: float = 5.0) -> None:
        """Cancel the jobs not started, terminate the workers (SIGTERM; SIGKILL after ``timeout_s``), join them."""
        with deferred():  # a second signal must not cut this short and leave workers behind
            processes = list((self._processes or {}).values())  # no public handle on the workers before 3.14
            self.shutdown(wait=False, cancel_futures=True)
            for p in processes:
                if p.exitcode is None:
                    p.terminate()
            for p in processes:
                p.join(timeout_s)
                if p.exitcode is None:
                    p.kill()
                    p.join()


def run_command(cmd: list[str], timeout_s: float = 30.0, **kwargs) -> None:
    """``subprocess.run(cmd, check=True, **kwargs)`` for a child that stops as this process does: a stop here
    (SIGINT or SIGTERM, :func:`handled` while it runs) passes its signal on to the child and waits for it
    (``timeout_s``, then SIGKILL), so the child stops its own workers and removes its own temporary files
    (``subprocess.run`` would kill it after 0.25 s)."""
    with handled(), subprocess.Popen(cmd, **kwargs) as proc:
        try:
            proc.wait()
        except KeyboardInterrupt as stop:
            proc.send_signal(_signal_of(stop))
            try:
                proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                proc.kill()
            raise
    if proc.returncode:
        raise subprocess.CalledProcessError(proc.returncode, cmd)
