"""Where a figure was measured: the library versions, the CPU and the machine's load.

Every results file and every ``fti bench`` report carries :func:`machine` and
:func:`software_versions`, so a number in the docs can be checked against the
machine that produced it (a figure without them cannot be reproduced).
"""

from __future__ import annotations

import os
import platform
from importlib import metadata
from pathlib import Path

# the packages whose versions the results depend on (the physics, the arithmetic, the learned policies)
PACKAGES = ("fti", "numpy", "scipy", "numba", "mujoco", "gymnasium", "stable-baselines3", "torch")


def software_versions() -> dict:
    """Python's version and each of :data:`PACKAGES`' installed version (None where absent)."""
    out = {"python": platform.python_version()}
    for pkg in PACKAGES:
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def cpu_model() -> str:
    """The CPU's model name (Linux: ``/proc/cpuinfo``'s first ``model name``; elsewhere what
    :func:`platform.processor` gives, or ``"unknown"``)."""
    try:
        for line in Path("/proc/cpuinfo").read_text(errors="replace").splitlines():
            key, _, value = line.partition(":")
            if key.strip() in ("model name", "Model", "cpu model") and value.strip():
                return value.strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict:
    """The CPU model, the CPUs this process may use, the OS and the 1-minute load average now."""
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        usable = os.cpu_count()
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    return {"cpu_model": cpu_model(), "cpu_count": os.cpu_count(), "usable_cpus": usable,
            "platform": platform.platform(), "load_average_1min": load}


def record() -> dict:
    """What a measurement records beside its numbers: ``{"machine": ..., "versions": ...}``."""
    return {"machine": machine(), "versions": software_versions()}
