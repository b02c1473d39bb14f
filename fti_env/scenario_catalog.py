"""Find and load scenarios by name (``paper/fig6``, under the shipped
``configs/scenarios/``), by YAML path, or from a dict: a file holding one
scenario gives a :class:`~fti_env.scenario.Scenario`, a file with a ``family:``
key a :class:`~fti_env.scenario_family.ScenarioFamily`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fti_env.config_files import config_path, read_yaml
from fti_env.scenario import Scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.validation import ConfigError

SCENARIO_DIR = config_path("scenarios")


def available_scenarios() -> list[str]:
    """Names of the YAML files under configs/scenarios, e.g. ``paper/fig6``, ``random/train``."""
    return sorted(str(p.relative_to(SCENARIO_DIR).with_suffix("")) for p in SCENARIO_DIR.rglob("*.yaml"))


def resolve_source(spec: Any) -> tuple[Any, str]:
    """Turn a name, path or dict into (parsed config, source label)."""
    if isinstance(spec, dict):
        name = spec.get("name")
        return spec, name if isinstance(name, str) and name.strip() and name.isprintable() else "<dict>"
    if isinstance(spec, Path) or (isinstance(spec, str) and spec.endswith((".yaml", ".yml"))):
        path = Path(spec)
        if not path.is_file():
            raise ConfigError(f"scenario: file {str(path)!r} does not exist")
        return read_yaml(path), str(path)
    if isinstance(spec, str):
        path = SCENARIO_DIR / f"{spec}.yaml"
        if not path.is_file():
            raise ConfigError(f"scenario: unknown scenario {spec!r}; available: {available_scenarios()}")
        return read_yaml(path), spec
    raise ConfigError(f"scenario: expected a name, a YAML path or a dict, got {type(spec).__name__}")


def load_scenario(spec: Any):
    """A :class:`Scenario`, or a :class:`~fti_env.scenario_family.ScenarioFamily` for a family file."""
    if isinstance(spec, (Scenario, ScenarioFamily)):
        return spec
    cfg, source = resolve_source(spec)
    return build_from_config(cfg, source, Scenario, ScenarioFamily)


def build_from_config(cfg: Any, source: str, scenario_cls: type, family_cls: type):
    """``family_cls.from_config`` for a mapping with a ``family:`` key, else ``scenario_cls.from_config``, the
    scenario named ``source`` when it does not name itself (the loaders of the wall and of the surface task)."""
    if isinstance(cfg, dict) and "family" in cfg:
        return family_cls.from_config(cfg, source)
    if isinstance(cfg, dict) and "name" not in cfg:
        cfg = {**cfg, "name": source}
    return scenario_cls.from_config(cfg, source)
