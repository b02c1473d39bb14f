"""A surface scenario is data: the nominal part and how the true one differs, the stroke on it, f_d(t),
the contact (k_e(t), damping, friction), the sensor and its delay, the start, the rates. Loaded from YAML
under ``configs/surface_scenarios/`` by name (``surface/train`` is ``configs/surface_scenarios/train.yaml``), from a path or a dict (:func:`load_surface_scenario`); a file
with a ``family:`` key is a randomized family (:class:`SurfaceFamily`).

Keys (SI; defaults in brackets):

- ``name`` [the file's name], ``description`` [""]
- ``surface``: the nominal surface (:func:`fti_env.surfaces.surface_from_config`: kind, pose, parameters, features)
- ``surface_error``: the true surface's difference from it, fixed numbers (a family draws them):
  ``offset_m`` [0] (along the nominal normal, toward the tool), ``tilt_rad`` [0], ``tilt_azimuth_rad`` [0]
  (the tilt axis in the nominal tangent plane at the pose's origin, from its local x axis),
  ``curvature_scale`` [1] (:mod:`fti_env.surfaces.uncertainty`; pivot: the nominal pose's origin)
- ``stroke``: the path on the nominal surface and its speed (:mod:`fti_env.surface_stroke`)
- ``force``: f_d(t) along the normal (:mod:`fti_env.desired_force`)
- ``x_d_depth_m``: the desired trajectory x_d lies this deep below the nominal surface along its normal
- ``contact``: ``stiffness`` (:mod:`fti_env.wall_stiffness`), ``damping_n_s_per_m`` [0], ``mu`` [0] (Coulomb
  friction), ``friction_v_eps_m_s`` [0.02] (the regularisation's speed, :mod:`fti_env.surface_contact`)
- ``sensor``: ``ideal`` or a sensor model (:mod:`fti_env.force_sensor`), applied per axis [ideal];
  ``sensor_delay_steps`` [0]: the observed wrench is this many control periods old
- ``initial``: ``{kind: just_contact}`` (the tool sphere touching the true surface) or
  ``{kind: standoff, standoff_m: 0.01}`` (that far from it along the nominal normal) [just_contact]
- ``duration_s`` [4.0], ``control_hz`` [500], ``physics_hz`` [2000], ``safety_force_n`` [300],
  ``contact_loss_limit_s`` [1.0] (as :mod:`fti_env.scenario`)

:func:`check_surface_feasible` refuses, before any work, what no controller could do; each error names the
field, the value and the bound:

1. episode size (:data:`fti_env.feasibility.MAX_DURATION_S`, ``MAX_PHYSICS_HZ``), the stroke ends inside the
   episode, ``sensor_delay_steps`` shorter than the episode;
2. the stroke lies on the nominal surface (no point past a cylinder's or sphere's rim);
3. the tool fits the true surface: its smallest concave radius along the path above the tool radius
   (the surfaces check their own kinds; this checks the path on the drawn true surface);
4. reach and joint limits along the path: the arm's IK (tool along the nominal normal) at the start pose
   and at 5 points of the path, each inside the joint limits;
5. f_d below ``safety_force_n`` and the arm's press limit (:func:`fti_env.feasibility.arm_press_limit_n`);
6. k_e within the physics-rate and control-rate bounds of :mod:`fti_env.feasibility` (rule 1), with the
   largest tilt of the true normal from the arm's x axis along the path as the slope;
7. the motion within ``MAX_TOOL_SPEED_M_S`` and ``MAX_TOOL_ACCELERATION_M_S2``, and a normal the control rate can
   follow: the nominal base surface's normal (features' kinks aside) turns by at most
   :data:`MAX_TURN_PER_PERIOD_RAD` per control period at the peak speed;
8. friction the held-over-a-period contact can integrate: the regularised friction is a viscous
   damping ``mu f_n / v_eps`` near stick, applied explicitly over a control period ``T``, so
   ``mu max f_d T / (m_min v_eps) <= 1`` (half the explicit limit 2; ``m_min`` the smallest effective mass
   of the workspace, :func:`fti_env.feasibility.worst_inverse_mass_per_kg`);
9. sensor errors below ``safety_force_n`` (rule 9 of :mod:`fti_env.feasibility`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fti_env.arm import load_model, solve_start_pose
from fti_env.config_files import config_path, read_yaml
from fti_env.desired_force import DesiredForce, force_class
from fti_env.feasibility import (
    MAX_DURATION_S,
    MAX_PHYSICS_HZ,
    MAX_TOOL_ACCELERATION_M_S2,
    MAX_TOOL_SPEED_M_S,
    check_force_limits,
    check_sensor,
    control_stiffness_bound_n_per_m,
    stiffness_bound_n_per_m,
    worst_inverse_mass_per_kg,
)
from fti_env.force_sensor import SensorModel
from fti_env.scenario import ControlGrid
from fti_env.scenario_catalog import build_from_config, resolve_source
from fti_env.scenario_family import first_valid_draw
from fti_env.surface_model import orientation_quat
from fti_env.surface_stroke import STROKE_KINDS, Stroke, lift
from fti_env.surfaces import (
    TOOL_RADIUS_M,
    Surface,
    SurfaceError,
    feature_kinds,
    surface_from_config,
    true_surface,
)
from fti_env.surfaces.freeform import Freeform
from fti_env.surfaces.uncertainty import (
    MAX_CURVATURE_SCALE,
    MAX_OFFSET_M,
    MAX_TILT_RAD,
    MIN_CURVATURE_SCALE,
)
from fti_env.validation import (
    ConfigError,
    as_float,
    as_int,
    as_name,
    as_text,
    check_keys,
    choice,
    exact,
    float_list,
    from_source,
    non_negative,
    positive,
)
from fti_env.wall_stiffness import StiffnessSchedule

INITIAL_KINDS = ("just_contact", "standoff")
#: the shipped surface scenarios, named ``surface/<file>``: a folder of their own beside ``scenarios/``, whose
#: files every loader of today's task reads as wall scenarios
SCENARIO_DIR = config_path("surface_scenarios")
MAX_STANDOFF_M = 0.03
MAX_DEPTH_M = 0.05
MAX_MU = 1.0
MAX_DELAY_STEPS = 50
MAX_TURN_PER_PERIOD_RAD = 0.01
N_REACH_POINTS = 5
_KEYS = ["name", "description", "surface", "surface_error", "stroke", "force", "x_d_depth_m", "contact", "sensor",
         "sensor_delay_steps", "initial", "duration_s", "control_hz", "physics_hz", "safety_force_n",
         "contact_loss_limit_s"]


@dataclass(frozen=True, eq=False)
class SurfaceScenario(ControlGrid):
    name: str
    nominal: Surface
    true: Surface
    error: SurfaceError
    stroke: Stroke
    force: DesiredForce
    x_d_depth_m: float
    stiffness: StiffnessSchedule
    damping_n_s_per_m: float = 0.0
    mu: float = 0.0
    friction_v_eps_m_s: float = 0.02
    sensor: SensorModel = field(default_factory=SensorModel)
    sensor_delay_steps: int = 0
    initial: str = "just_contact"
    standoff_m: float = 0.0
    duration_s: float = 4.0
    control_hz: int = 500
    physics_hz: int = 2000
    safety_force_n: float = 300.0
    contact_loss_limit_s: float = 1.0
    description: str = ""
    tilt_azimuth_rad: float = 0.0
    config: dict = field(default_factory=dict, repr=False)

    @classmethod
    def from_config(cls, cfg: Any, source: str = "scenario") -> SurfaceScenario:
        try:
            return cls._from_config(cfg, source)
        except ConfigError as exc:
            raise from_source(exc, source) from None

    @classmethod
    def _from_config(cls, cfg: Any, source: str) -> SurfaceScenario:
        cfg = check_keys("scenario", cfg, _KEYS, required=["surface", "stroke", "force", "x_d_depth_m", "contact"])
        nominal = surface_from_config(cfg["surface"], "surface")
        e = check_keys("surface_error", cfg.get("surface_error") or {},
                       ["offset_m", "tilt_rad", "tilt_azimuth_rad", "curvature_scale"])
        offset = as_float("surface_error.offset_m", e.get("offset_m", 0.0), low=-MAX_OFFSET_M, high=MAX_OFFSET_M)
        tilt = as_float("surface_error.tilt_rad", e.get("tilt_rad", 0.0), low=0.0, high=MAX_TILT_RAD)
        azimuth = as_float("surface_error.tilt_azimuth_rad", e.get("tilt_azimuth_rad", 0.0), low=-2 * math.pi,
                           high=2 * math.pi)
        scale = as_float("surface_error.curvature_scale", e.get("curvature_scale", 1.0), low=MIN_CURVATURE_SCALE,
                         high=MAX_CURVATURE_SCALE)
        m = nominal.pose.matrix
        axis = math.cos(azimuth) * m[:, 0] + math.sin(azimuth) * m[:, 1]
        error = SurfaceError(offset, tilt, axis, nominal.pose.position_m.copy(), scale)
        try:
            true = true_surface(nominal, error)
            if isinstance(getattr(true, "base", true), Freeform):
                getattr(true, "base", true).check("surface_error.curvature_scale", TOOL_RADIUS_M)
        except ConfigError as exc:
            raise ConfigError(f"surface_error: the true surface is not valid: {exc}") from None
        c = check_keys("contact", cfg["contact"], ["stiffness", "damping_n_s_per_m", "mu", "friction_v_eps_m_s"],
                       required=["stiffness"])
        init = cfg.get("initial", {"kind": "just_contact"})
        if not isinstance(init, dict) or "kind" not in init:
            raise ConfigError(f"initial: expected a mapping with 'kind' (one of {list(INITIAL_KINDS)})")
        kind = choice("initial.kind", init["kind"], INITIAL_KINDS)
        standoff = 0.0
        if kind == "standoff":
            init = check_keys("initial", init, ["kind", "standoff_m"], required=["standoff_m"])
            standoff = as_float("initial.standoff_m", init["standoff_m"], low=0.0, high=MAX_STANDOFF_M,
                                low_inclusive=False)
        else:
            check_keys("initial", init, ["kind"])
        control_hz = as_int("control_hz", cfg.get("control_hz", 500), low=1)
        physics_hz = as_int("physics_hz", cfg.get("physics_hz", 2000), low=2000, high=MAX_PHYSICS_HZ)
        if physics_hz % control_hz:
            raise ConfigError(f"physics_hz: must be a multiple of control_hz ({control_hz}), got {physics_hz}")
        duration = as_float("duration_s", cfg.get("duration_s", 4.0), low=0.0, low_inclusive=False,
                            high=MAX_DURATION_S)
        if abs(duration * control_hz - round(duration * control_hz)) > 1e-9:
            raise ConfigError(f"duration_s: must be a whole number of control periods (1/{control_hz} s), "
                              f"got {exact(duration)}")
        sc = cls(
            name=as_name("name", cfg.get("name", source)),
            description=as_text("description", cfg.get("description", "")),
            nominal=nominal, true=true, error=error, tilt_azimuth_rad=azimuth,
            stroke=Stroke.from_config(cfg["stroke"]),
            force=DesiredForce.from_config(cfg["force"]),
            x_d_depth_m=as_float("x_d_depth_m", cfg["x_d_depth_m"], low=0.0, high=MAX_DEPTH_M),
            stiffness=StiffnessSchedule.from_config(c["stiffness"], "contact.stiffness"),
            damping_n_s_per_m=non_negative("contact.damping_n_s_per_m", c.get("damping_n_s_per_m", 0.0)),
            mu=as_float("contact.mu", c.get("mu", 0.0), low=0.0, high=MAX_MU),
            friction_v_eps_m_s=as_float("contact.friction_v_eps_m_s", c.get("friction_v_eps_m_s", 0.02), low=1e-4,
                                        high=1.0),
            sensor=SensorModel.from_config(cfg.get("sensor")),
            sensor_delay_steps=as_int("sensor_delay_steps", cfg.get("sensor_delay_steps", 0), low=0,
                                      high=MAX_DELAY_STEPS),
            initial=kind, standoff_m=standoff,
            duration_s=duration, control_hz=control_hz, physics_hz=physics_hz,
            safety_force_n=positive("safety_force_n", cfg.get("safety_force_n", 300.0)),
            contact_loss_limit_s=positive("contact_loss_limit_s", cfg.get("contact_loss_limit_s", 1.0)),
            config=dict(cfg),
        )
        check_surface_feasible(sc)
        return sc

    def to_config(self) -> dict:
        return dict(self.config)

    # ------------------------------------------------------------------ derived geometry
    def start_center_m(self) -> np.ndarray:
        """The tool sphere's centre at the start: on the line along the nominal normal through the path's first
        point, where the sphere touches the true surface, then ``standoff_m`` further out along that normal."""
        p0, _, n0 = (a[0] for a in lift(self.nominal, self.stroke, np.zeros(1)))
        lam = TOOL_RADIUS_M
        for _ in range(50):  # sd is 1-Lipschitz: this root finding on the line converges fast (n . n_true ~ 1)
            q = self.true.query(p0 + lam * n0)
            gap = q.signed_distance_m[0] - TOOL_RADIUS_M
            lam -= gap / max(float(np.dot(n0, q.normal[0])), 0.1)
            if abs(gap) < 1e-12:
                break
        return p0 + (lam + self.standoff_m) * n0

    def start_pose(self) -> np.ndarray:
        """The arm's joint angles at the start (the tool tip site at the sphere's front, tool along -normal)."""
        return _start_pose(self)


@functools.lru_cache(maxsize=256)
def _model():
    return load_model()


def _ik(point_m: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Joint angles putting the tool tip site at ``point_m`` with the tool along -normal; RuntimeError if out of reach."""
    q_tool = orientation_quat(normal[None, :])[0]
    return solve_start_pose(_model(), point_m, q_tool=q_tool)


_START_CACHE: dict = {}


def _start_pose(sc: SurfaceScenario) -> np.ndarray:
    key = id(sc)
    hit = _START_CACHE.get(key)
    if hit is not None and hit[0] is sc:
        return hit[1]
    _, _, n0 = (a[0] for a in lift(sc.nominal, sc.stroke, np.zeros(1)))
    center = sc.start_center_m()
    q = _ik(center - TOOL_RADIUS_M * n0, n0)
    if len(_START_CACHE) > 512:
        _START_CACHE.clear()
    _START_CACHE[key] = (sc, q)
    return q


# ---------------------------------------------------------------------- feasibility
def check_surface_feasible(sc: SurfaceScenario) -> None:
    """Raise :class:`ConfigError` for the first rule of the module docstring that ``sc`` breaks."""
    safety = sc.safety_force_n
    T = sc.control_period_s
    # 1. sizes and times
    if sc.sensor_delay_steps >= sc.n_control_steps:
        raise ConfigError(f"sensor_delay_steps: {sc.sensor_delay_steps} is not shorter than the episode "
                          f"({sc.n_control_steps} control periods)")
    if sc.stroke.end_s > sc.duration_s:
        raise ConfigError(f"stroke: the motion ends at {exact(sc.stroke.end_s)} s (start_s + 1.875 length / speed), "
                          f"after duration_s = {exact(sc.duration_s)} s")
    # 5. f_d
    f_max = sc.force.max_n()
    check_force_limits(f_max, safety)
    # 9. sensor
    check_sensor(sc.sensor, safety)
    # 7. motion
    law = sc.stroke.time_law()
    v_s, a_s = law.peak_speed_m_s(), law.peak_acceleration_m_s2()
    if not v_s <= MAX_TOOL_SPEED_M_S:
        raise ConfigError(f"stroke.speed_m_s: peak speed {exact(v_s)} m/s exceeds {exact(MAX_TOOL_SPEED_M_S)} m/s")
    if not a_s <= MAX_TOOL_ACCELERATION_M_S2:
        raise ConfigError(f"stroke: peak acceleration {exact(a_s)} m/s^2 exceeds {exact(MAX_TOOL_ACCELERATION_M_S2)} "
                          f"m/s^2")
    # 2. the stroke on the nominal surface
    s = np.linspace(0.0, sc.stroke.total_length_m, 201)
    point, _, normal = lift(sc.nominal, sc.stroke, s)
    if not np.all(np.isfinite(point)):
        bad = float(s[np.flatnonzero(~np.all(np.isfinite(point), axis=1))[0]])
        raise ConfigError(f"stroke: the path leaves the nominal surface (past its rim) at s = {exact(bad)} m")
    # the base surface's turning (a burr's, an indent's or a step's kinks are events the law meets, not a
    # curvature the control rate must follow)
    base_normal = lift(getattr(sc.nominal, "base", sc.nominal), sc.stroke, s)[2]
    turn = np.arccos(np.clip(np.sum(base_normal[1:] * base_normal[:-1], axis=1), -1.0, 1.0)) / (s[1] - s[0])
    per_period = float(np.max(turn)) * v_s * T
    if per_period > MAX_TURN_PER_PERIOD_RAD:
        raise ConfigError(f"stroke: the nominal normal turns by up to {exact(per_period)} rad per control period "
                          f"(at the peak speed), above {exact(MAX_TURN_PER_PERIOD_RAD)} rad")
    # 3. the tool fits the true surface along the path
    q = sc.true.query(point)
    k_min = float(np.min(q.curvature_1_per_m))
    if k_min < 0.0 and -1.0 / k_min <= TOOL_RADIUS_M:
        raise ConfigError(f"surface: along the path the true surface's concave radius {exact(-1.0 / k_min)} m is not "
                          f"above the tool radius {exact(TOOL_RADIUS_M)} m")
    # 6. stiffness against the rates, with the true normal's largest tilt from the x axis as the slope
    cos_tilt = float(np.min(np.abs(q.normal[:, 0])))
    if cos_tilt < 0.2:
        raise ConfigError(f"surface: the true normal along the path tilts {exact(math.degrees(math.acos(cos_tilt)))} "
                          f"degrees from the arm's x axis, beyond the bound {exact(math.degrees(math.acos(0.2)))}")
    slope = math.sqrt(max(0.0, 1.0 - cos_tilt * cos_tilt)) / cos_tilt
    k_max = max(sc.stiffness.values_n_per_m)
    for bound, what in ((stiffness_bound_n_per_m(sc.physics_hz, slope), f"physics_hz = {sc.physics_hz}"),
                        (control_stiffness_bound_n_per_m(sc.control_hz, slope), f"control_hz = {sc.control_hz}")):
        if k_max > bound:
            raise ConfigError(f"contact.stiffness.k_e_n_per_m: {exact(k_max)} N/m exceeds {exact(bound)} N/m, the bound "
                              f"at {what} (fti_env.feasibility rule 1, slope {exact(slope)})")
    # 8. friction
    m_min = 1.0 / worst_inverse_mass_per_kg(slope)
    ratio = sc.mu * f_max * T / (m_min * sc.friction_v_eps_m_s)
    if ratio > 1.0:
        raise ConfigError(f"contact.friction_v_eps_m_s: {exact(sc.friction_v_eps_m_s)} m/s makes mu f_d T / (m v_eps) = "
                          f"{exact(ratio)} (mu {exact(sc.mu)}, max f_d {exact(f_max)} N, T {exact(T)} s, m {exact(m_min)} "
                          f"kg), above the bound 1; raise it to at least "
                          f"{exact(sc.mu * f_max * T / m_min)} m/s")
    # 4. reach and joint limits: the start and points along the path
    try:
        sc.start_pose()
    except RuntimeError as exc:
        raise ConfigError(f"initial: {exc}") from None
    idx = np.linspace(0, len(s) - 1, N_REACH_POINTS).round().astype(int)
    for i in idx:
        try:
            _ik(point[i], normal[i])
        except RuntimeError as exc:
            raise ConfigError(f"stroke: at s = {exact(float(s[i]))} m the path point {point[i].tolist()} is out of "
                              f"the arm's reach with the tool along the normal: {exc}") from None


# ---------------------------------------------------------------------- families
_FAMILY_KEYS = ["surfaces", "feature_probability", "features", "position_jitter_m", "normal_tilt_rad",
                "surface_error", "strokes", "speed_m_s", "f_d_n", "force_kinds", "x_d_depth_m", "k_e_n_per_m",
                "stiffness_switch_probability", "stiffness_switch_ratio", "damping_n_s_per_m", "mu",
                "sensor_delay_steps", "noise_probability", "noise_std_n", "standoff_probability", "standoff_m"]
#: the nominal surface's origin of a family draw, before the jitter: today's wall point at mid-stroke height
ORIGIN_M = (0.4, 0.0, 0.42)
#: the families' friction regularisation speed (m/s): rule 8 holds with it up to mu = 0.6 at f_d = 80 N
FAMILY_V_EPS_M_S = 0.03


def _range(field: str, value, low=None, high=None) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)):
        value = [value, value]
    lo, hi = float_list(field, value, length=2)
    lo = as_float(f"{field}[0]", lo, low=low, high=high)
    hi = as_float(f"{field}[1]", hi, low=low, high=high)
    if hi < lo:
        raise ConfigError(f"{field}: expected [low, high] with low <= high, got [{exact(lo)}, {exact(hi)}]")
    return lo, hi


def _u(rng: np.random.Generator, r: tuple[float, float]) -> float:
    return float(rng.uniform(*r))


def _ranges(field: str, cfg: Any) -> dict:
    """``{name: [lo, hi] | value | [choice, ...] of strings}`` as {name: (lo, hi) | tuple of strings}."""
    cfg = check_keys(field, {} if cfg is None else cfg, list(cfg or {}))
    out = {}
    for k, v in cfg.items():
        if isinstance(v, (list, tuple)) and v and all(isinstance(x, str) for x in v):
            out[k] = tuple(v)
        elif isinstance(v, str):
            out[k] = (v,)
        else:
            out[k] = _range(f"{field}.{k}", v)
    return out


def _draw_params(rng, ranges: dict) -> dict:
    out = {}
    for k, r in ranges.items():
        if isinstance(r[0], str):
            out[k] = str(r[int(rng.integers(len(r)))])
        else:
            out[k] = _u(rng, r)
    return out


@dataclass(frozen=True, eq=False)
class SurfaceFamily:
    """A randomized family of surface scenarios (``family:`` ranges, ``base:`` fixed scenario keys). Each draw
    picks a surface kind (uniform, file order), features with ``feature_probability`` (one kind, uniform), a
    nominal pose (origin :data:`ORIGIN_M` jittered by ``position_jitter_m`` per axis, normal tilted from -x by
    ``normal_tilt_rad`` about a uniform azimuth), the true surface's error, a stroke kind and its ranges, the
    speed, f_d and its kind, k_e (log-uniform, a switch with ``stiffness_switch_probability``), damping, mu,
    the delay (uniform integer), the sensor noise, the start. A draw the scenario checks refuse is drawn again
    (up to :data:`fti_env.scenario_family.MAX_DRAWS` times)."""

    name: str
    base: dict
    ranges: dict
    description: str = ""

    @classmethod
    def from_config(cls, cfg: dict, source: str = "family") -> SurfaceFamily:
        try:
            cfg = check_keys(source, cfg, ["name", "description", "family", "base"], required=["family"])
            f = check_keys("family", cfg["family"], _FAMILY_KEYS, required=_FAMILY_KEYS)
            r: dict[str, Any] = {}
            surfaces = f["surfaces"]
            if not isinstance(surfaces, dict) or not surfaces:
                raise ConfigError("family.surfaces: expected a non-empty mapping {kind: {param: range}}")
            r["surfaces"] = {str(k): _ranges(f"family.surfaces.{k}", v) for k, v in surfaces.items()}
            features = f["features"] or {}
            for k in features:
                choice("family.features", k, feature_kinds())
            r["features"] = {str(k): _ranges(f"family.features.{k}", v) for k, v in features.items()}
            r["feature_probability"] = as_float("family.feature_probability", f["feature_probability"], low=0, high=1)
            strokes = f["strokes"]
            if not isinstance(strokes, dict) or not strokes:
                raise ConfigError("family.strokes: expected a non-empty mapping {kind: {param: range}}")
            for k in strokes:
                choice("family.strokes", k, STROKE_KINDS)
            r["strokes"] = {str(k): _ranges(f"family.strokes.{k}", v) for k, v in strokes.items()}
            kinds = f["force_kinds"]
            if not isinstance(kinds, dict) or not kinds:
                raise ConfigError("family.force_kinds: expected a non-empty mapping")
            r["force_kinds"] = {str(k): force_class(k, "family.force_kinds").parse_ranges(v, f"family.force_kinds.{k}")
                                for k, v in kinds.items()}
            r["surface_error"] = _ranges("family.surface_error", check_keys(
                "family.surface_error", f["surface_error"], ["offset_m", "tilt_rad", "curvature_scale"],
                required=["offset_m", "tilt_rad", "curvature_scale"]))
            for key in ("position_jitter_m", "normal_tilt_rad", "speed_m_s", "f_d_n", "x_d_depth_m", "k_e_n_per_m",
                        "stiffness_switch_ratio", "damping_n_s_per_m", "mu", "noise_std_n", "standoff_m",
                        "sensor_delay_steps"):
                r[key] = _range(f"family.{key}", f[key], low=0.0)
            for key in ("stiffness_switch_probability", "noise_probability", "standoff_probability"):
                r[key] = as_float(f"family.{key}", f[key], low=0.0, high=1.0)
            base = dict(cfg.get("base") or {})
            for key in ("surface", "surface_error", "stroke", "force", "contact", "sensor", "name", "initial",
                        "sensor_delay_steps", "x_d_depth_m"):
                if key in base:
                    raise ConfigError(f"base.{key}: drawn by the family, not allowed in base")
            fam = cls(name=as_name("name", cfg.get("name", source)), base=base, ranges=r,
                      description=as_text("description", cfg.get("description", "")))
            fam.sample(np.random.default_rng(0))  # validates base and the ranges against the scenario schema
            return fam
        except ConfigError as exc:
            raise from_source(exc, source) from None

    def sample(self, rng: np.random.Generator, name: str | None = None) -> SurfaceScenario:
        return first_valid_draw(self.name,
                                lambda: SurfaceScenario.from_config(self.draw_config(rng, name), source=self.name))

    def draw_config(self, rng: np.random.Generator, name: str | None = None) -> dict:
        """One member's scenario mapping (every number drawn in a fixed order)."""
        r = self.ranges
        duration = as_float("base.duration_s", self.base.get("duration_s", 4.0))
        kinds = list(r["surfaces"])
        kind = kinds[int(rng.integers(len(kinds)))]
        params = dict(r["surfaces"][kind])
        surface: dict[str, Any] = {"kind": kind}
        if kind == "freeform":
            n = round(_u(rng, params.get("n_bumps", (3.0, 3.0))))
            surface.update(Freeform.draw_config(rng, n, _u(rng, params.get("extent_m", (0.15, 0.15))),
                                                params["height_m"], params["width_m"]))
        else:
            surface.update(_draw_params(rng, params))
        # the pose: origin jittered, the normal -x tilted about a random axis in the y-z plane
        jitter = rng.uniform(-1.0, 1.0, 3) * _u(rng, r["position_jitter_m"])
        tilt, azimuth = _u(rng, r["normal_tilt_rad"]), float(rng.uniform(0.0, 2.0 * math.pi))
        base_m = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # local z = -x, local x = +z
        from scipy.spatial.transform import Rotation
        axis = np.array([0.0, math.cos(azimuth), math.sin(azimuth)])
        matrix = Rotation.from_rotvec(tilt * axis).as_matrix() @ base_m
        surface["pose"] = {"position_m": (np.asarray(ORIGIN_M) + jitter).tolist(), "matrix": matrix.tolist()}
        if r["features"] and rng.uniform() < r["feature_probability"]:
            fk = list(r["features"])
            fkind = fk[int(rng.integers(len(fk)))]
            surface["features"] = [{"kind": fkind, **_draw_params(rng, r["features"][fkind])}]
        err = r["surface_error"]
        error = {"offset_m": _u(rng, err["offset_m"]), "tilt_rad": _u(rng, err["tilt_rad"]),
                 "tilt_azimuth_rad": float(rng.uniform(0.0, 2.0 * math.pi)),
                 "curvature_scale": _u(rng, err["curvature_scale"])}
        sk = list(r["strokes"])
        skind = sk[int(rng.integers(len(sk)))]
        stroke = {"kind": skind, **_draw_params(rng, r["strokes"][skind])}
        if "passes" in stroke:
            stroke["passes"] = round(stroke["passes"])
        stroke["speed_m_s"] = _u(rng, r["speed_m_s"])
        stroke["start_s"] = 0.5
        # the stroke starts below the origin and runs up (today's motion direction, +z = local +x)
        length = Stroke.from_config({**stroke, "speed_m_s": 0.1}).total_length_m if skind != "raster" else \
            stroke["length_m"]
        stroke["start_m"] = [-0.5 * min(length, 0.4), 0.0 if skind != "raster" else
                             -0.5 * (stroke.get("passes", 3) - 1) * stroke.get("pitch_m", 0.03)]
        f_d = _u(rng, r["f_d_n"])
        fkinds = list(r["force_kinds"])
        fkind = fkinds[int(rng.integers(len(fkinds)))]
        force = force_class(fkind).draw(r["force_kinds"][fkind], f_d, duration, rng)
        lo, hi = r["k_e_n_per_m"]
        k_e = float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        if rng.uniform() < r["stiffness_switch_probability"]:
            a, b = r["stiffness_switch_ratio"]
            k2 = k_e * float(math.exp(rng.uniform(math.log(a), math.log(b))))
            stiffness = {"kind": "piecewise", "k_e_n_per_m": [k_e, k2],
                         "switch_times_s": [round(float(rng.uniform(0.3, 0.7)) * duration, 3)]}
        else:
            stiffness = {"kind": "constant", "k_e_n_per_m": k_e}
        mu = _u(rng, r["mu"])
        contact = {"stiffness": stiffness, "damping_n_s_per_m": _u(rng, r["damping_n_s_per_m"]), "mu": mu}
        d_lo, d_hi = r["sensor_delay_steps"]
        delay = int(rng.integers(int(d_lo), int(d_hi) + 1))
        sensor: Any = "ideal"
        if rng.uniform() < r["noise_probability"]:
            sensor = {"noise_std_n": _u(rng, r["noise_std_n"]), "lowpass_hz": 200.0}
        initial: dict = {"kind": "just_contact"}
        if rng.uniform() < r["standoff_probability"]:
            initial = {"kind": "standoff", "standoff_m": max(1e-4, _u(rng, r["standoff_m"]))}
        cfg = {**self.base, "name": name or self.name, "surface": surface, "surface_error": error, "stroke": stroke,
               "force": force, "x_d_depth_m": _u(rng, r["x_d_depth_m"]), "contact": contact, "sensor": sensor,
               "sensor_delay_steps": delay, "initial": initial}
        # friction's regularisation speed: one value for every draw, inside rule 8 for the shipped ranges
        cfg["contact"]["friction_v_eps_m_s"] = FAMILY_V_EPS_M_S
        return cfg


# ---------------------------------------------------------------------- loading
def load_surface_scenario(spec: Any):
    """A :class:`SurfaceScenario` or a :class:`SurfaceFamily` from a name (``surface/<file>``, :data:`SCENARIO_DIR`) (e.g.
    ``surface/train``), a YAML path, a mapping, or one of those objects."""
    if isinstance(spec, (SurfaceScenario, SurfaceFamily)):
        return spec
    if isinstance(spec, str) and spec.startswith("surface/") and not spec.endswith((".yaml", ".yml")):
        path = SCENARIO_DIR / f"{spec[len('surface/'):]}.yaml"
        if not path.is_file():
            raise ConfigError(f"scenario: unknown surface scenario {spec!r}; available: {surface_scenario_names()}")
        cfg, source = read_yaml(path), spec
    else:
        cfg, source = resolve_source(spec)
    return build_from_config(cfg, source, SurfaceScenario, SurfaceFamily)


def surface_scenario_names() -> list[str]:
    """The shipped surface scenarios and families, ``surface/<file>`` for each YAML in :data:`SCENARIO_DIR`."""
    return sorted(f"surface/{p.stem}" for p in SCENARIO_DIR.glob("*.yaml"))


__all__ = ["SurfaceFamily", "SurfaceScenario", "check_surface_feasible", "load_surface_scenario"]
