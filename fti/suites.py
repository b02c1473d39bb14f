"""Benchmark suites: versioned YAML under ``configs/suites/`` listing concrete scenarios.

A suite names exactly what a result was run on: each entry of ``scenarios`` is
a preset name (``paper/fig6``) or a full scenario mapping (as written by
``fti suite build``), never a family. ``seeds`` are the env seeds every scenario
with randomness is run with (distinct integers >= 0, at most :data:`MAX_SUITE_SEEDS`);
a deterministic scenario (:func:`is_deterministic`) runs once. ``name`` is a
non-empty string on one line. A change to a suite's scenarios or seeds bumps its ``version``, but
what identifies a result is its **content hash** (:func:`suite_hash`: the
scenarios' full configs, the seeds run, the score and metric versions): results
whose hashes differ are never ranked or paired together, whatever their names.

Every scenario of a suite passed the scenario loader, whose feasibility check
rejects what no controller could keep under ``safety_force_n``;
``fti suite build`` redraws a rejected draw.

Suites shipped: ``paper`` (the seven section-4 presets), ``dev`` (36 draws from
``random/train``: used to select and monitor, e.g. by the agents' EvalCallback)
and ``test`` (36 draws from the wider ``random/test`` family with other seeds:
held out, never used for tuning, training or selection).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fti.metrics import METRICS_VERSION
from fti.score import SCORE_VERSION
from fti_env.config_files import config_path, dump_yaml, read_yaml
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.desired_force import FORCE_KINDS
from fti_env.validation import ConfigError, as_int, as_name, as_text, check_keys
from fti_env.wall_profile import profile_kinds

SUITE_DIR = config_path("suites")
#: the most seeds a suite may list: every scenario with noise runs once per seed
MAX_SUITE_SEEDS = 1000


@dataclass(frozen=True)
class Suite:
    name: str
    version: int
    scenarios: tuple[Scenario, ...]
    seeds: tuple[int, ...]
    description: str = ""

    @property
    def n_episodes(self) -> int:
        return len(self.scenarios) * len(self.seeds)


def is_deterministic(scenario: Scenario) -> bool:
    """True when every seed plays the same episode: the sensor adds no noise, the env's only random draw
    once a scenario is concrete (bias, low-pass and quantisation are deterministic)."""
    return scenario.sensor.noise_std_n == 0


def suite_hash(scenarios, seeds) -> str:
    """SHA-256 (first 16 hex digits) of the scenarios' configs, the seeds, and the score and metric versions."""
    blob = json.dumps({"scenarios": [s.to_config() for s in scenarios], "seeds": [int(x) for x in seeds],
                       "score_version": SCORE_VERSION, "metrics_version": METRICS_VERSION},
                      sort_keys=True, allow_nan=False)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def available_suites() -> list[str]:
    return sorted(p.stem for p in SUITE_DIR.glob("*.yaml"))


def load_suite(spec: str | Path) -> Suite:
    """A suite by name (``dev``) or by YAML path; errors name the file and the entry."""
    path = Path(spec)
    if not (isinstance(spec, Path) or str(spec).endswith((".yaml", ".yml"))):
        path = SUITE_DIR / f"{spec}.yaml"
        if not path.is_file():
            raise ConfigError(f"suite: unknown suite {str(spec)!r}; available: {available_suites()}")
    elif not path.is_file():
        raise ConfigError(f"suite: file {str(path)!r} does not exist")
    cfg = check_keys(str(path), read_yaml(path), ["name", "version", "description", "seeds", "scenarios",
                                                  "generated_by"], required=["name", "version", "seeds", "scenarios"])
    name = as_name(f"{path}: name", cfg["name"])
    version = as_int(f"{path}: version", cfg["version"], low=1)
    description = as_text(f"{path}: description", cfg.get("description", ""))
    as_text(f"{path}: generated_by", cfg.get("generated_by", ""))
    seeds = cfg["seeds"]
    if not isinstance(seeds, list) or not seeds:
        raise ConfigError(f"{path}: seeds: expected a non-empty list of integers, got {seeds!r}")
    if len(seeds) > MAX_SUITE_SEEDS:
        raise ConfigError(f"{path}: seeds: expected at most {MAX_SUITE_SEEDS} seeds, got {len(seeds)}")
    seeds = tuple(as_int(f"{path}: seeds[{i}]", s, low=0) for i, s in enumerate(seeds))
    first: dict[int, int] = {}
    for i, s in enumerate(seeds):  # a repeated seed would count its episodes twice
        if first.setdefault(s, i) != i:
            raise ConfigError(f"{path}: seeds[{i}]: seed {s} repeats seeds[{first[s]}]; seeds must be distinct")
    entries = cfg["scenarios"]
    if not isinstance(entries, list) or not entries:
        raise ConfigError(f"{path}: scenarios: expected a non-empty list, got {entries!r}")
    scenarios = []
    for i, entry in enumerate(entries):
        try:
            sc = load_scenario(entry)
        except ConfigError as exc:
            raise ConfigError(f"{path}: scenarios[{i}]: {exc}") from None
        if isinstance(sc, ScenarioFamily):
            raise ConfigError(f"{path}: scenarios[{i}]: {entry!r} is a family; a suite lists concrete scenarios")
        scenarios.append(sc)
    first_name: dict[str, int] = {}
    for i, sc in enumerate(scenarios):
        if first_name.setdefault(sc.name, i) != i:
            raise ConfigError(f"{path}: scenarios[{i}]: name {sc.name!r} repeats scenarios[{first_name[sc.name]}]; "
                              f"names must be unique")
    return Suite(name=name, version=version, scenarios=tuple(scenarios), seeds=seeds, description=description)


def _covers(scenarios: list[Scenario]) -> bool:
    profiles = {s.wall.profile.kind for s in scenarios}
    kinds = {s.force.kind for s in scenarios}
    return (len(profiles) == len(profile_kinds()) and len(kinds) == len(FORCE_KINDS) and any(s.wall.stiffness.switch_times_s for s in scenarios)
            and any(not s.sensor.is_ideal for s in scenarios) and any(s.sensor.is_ideal for s in scenarios))


def build_suite(name: str, family: str, n: int, seed: int, seeds: list[int], version: int,
                description: str) -> dict:
    """Draw ``n`` concrete scenarios from ``family`` with ``numpy.random.default_rng(seed)``.

    Each draw goes back through the scenario loader (:func:`load_scenario` of its
    config), whose feasibility check rejects what no controller could survive; a
    rejected draw is replaced by the next one. The whole draw is redone with the
    next seed until every profile, every f_d shape, a stiffness switch, and both
    ideal and noisy sensors appear, so coverage is guaranteed.
    """
    as_name("name", name)
    fam = load_scenario(family)
    if not isinstance(fam, ScenarioFamily):
        raise ConfigError(f"family: {family!r} is not a scenario family")
    if n < 1:
        raise ConfigError(f"n: must be >= 1, got {n}")
    for attempt in range(100):
        rng = np.random.default_rng(seed + attempt)
        drawn, rejected = [], []
        while len(drawn) < n:
            try:
                drawn.append(load_scenario(fam.sample(rng, name=f"{name}/{len(drawn):02d}").to_config()))
            except ConfigError as exc:
                rejected.append(str(exc))
                if len(rejected) > 10 * n:
                    raise ConfigError(f"family: {family!r}: {len(rejected)} of its draws are infeasible "
                                      f"(last: {exc}); fix the family's ranges") from None
        if _covers(drawn):
            break
    else:
        raise ConfigError(f"n: {n} draws never cover every profile and f_d shape; use more")
    return {
        "name": name, "version": version, "description": description,
        "generated_by": f"fti suite build {name} --family {family} --n {n} --seed {seed + attempt} "
                        f"--seeds {' '.join(map(str, seeds))} --version {version}"
                        + (f" ({len(rejected)} infeasible draws replaced)" if rejected else ""),
        "seeds": list(seeds),
        "scenarios": [s.to_config() for s in drawn],
    }


def write_suite(cfg: dict, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        dump_yaml(cfg, fh, sort_keys=False, width=120)
    return path
