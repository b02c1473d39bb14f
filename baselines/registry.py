"""Controllers by name: ``make_controller("lee_buss:paper")``.

A name is ``<controller>:<preset>``; ``fti eval`` and the leaderboard use these names. On
``FTI/SurfaceTracking-v0``: ``<controller>:<preset>@surface``, a 1-D law acting along the normal estimate
(:class:`baselines.along_normal.AlongNormal`), and the privileged ceiling estimate ``oracle:default``
(:mod:`baselines.oracle`, never ranked).
"""

from __future__ import annotations

from baselines.admittance_pi import AdmittancePI
from baselines.along_normal import AlongNormal
from baselines.controller import Controller
from baselines.duan_variable_damping import DuanVariableDamping
from baselines.jung_hsia_bonitz import JungHsiaBonitz
from baselines.lee_buss import LeeBuss
from baselines.oracle import Oracle
from baselines.pure_impedance import PureImpedance
from baselines.seraji_colbaugh import SerajiColbaugh
from fti_env.validation import ConfigError

CONTROLLERS: dict[str, type[Controller]] = {
    LeeBuss.name: LeeBuss,
    PureImpedance.name: PureImpedance,
    AdmittancePI.name: AdmittancePI,
    SerajiColbaugh.name: SerajiColbaugh,
    JungHsiaBonitz.name: JungHsiaBonitz,
    DuanVariableDamping.name: DuanVariableDamping,
}
SURFACE_SUFFIX = "@surface"  # "<law>:<preset>@surface": every law of CONTROLLERS along the normal estimate
PRIVILEGED_CONTROLLERS = {Oracle.name: Oracle}  # surface task only; they read info (ceiling estimates)


def controller_names() -> list[str]:
    """Every valid ``controller:preset`` name (the surface task's with ``@surface``, and the oracle)."""
    laws = [f"{name}:{preset}" for name, cls in CONTROLLERS.items() for preset in cls.presets()]
    oracles = [f"{name}:{preset}" for name, cls in PRIVILEGED_CONTROLLERS.items() for preset in cls.PRESETS]
    return sorted(laws + [law + SURFACE_SUFFIX for law in laws] + oracles)


def make_controller(spec: str):
    """A fresh controller from ``controller:preset`` (a ``Controller``; with ``@surface`` an ``AlongNormal``
    around it; ``oracle:default`` an ``Oracle``); unknown names list the valid ones."""
    if not isinstance(spec, str) or spec.count(":") != 1:
        raise ConfigError(f"controller: expected 'name:preset', got {spec!r}; valid: {controller_names()}")
    name, preset = spec.split(":")
    if name in PRIVILEGED_CONTROLLERS and preset in PRIVILEGED_CONTROLLERS[name].PRESETS:
        return PRIVILEGED_CONTROLLERS[name].from_preset(preset)
    surface = preset.endswith(SURFACE_SUFFIX)
    preset = preset.removesuffix(SURFACE_SUFFIX)
    if name not in CONTROLLERS or preset not in CONTROLLERS[name].presets():
        raise ConfigError(f"controller: unknown controller {spec!r}; valid: {controller_names()}")
    law = CONTROLLERS[name].from_preset(preset)
    return AlongNormal(law, spec) if surface else law
