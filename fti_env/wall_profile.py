"""Wall surface profile x_e(s): where the wall is along its normal.

The wall normal is the world +x axis; the tool presses in +x. ``s`` (m) is the
distance travelled along the wall from the start of the motion (world z minus
the motion's start height). The surface sits at ``x_e(s) = x_e + delta(s)``;
a positive delta moves the surface away from the tool (an indent), a negative
one toward it (a burr).

The paper (section 4) gives no dimensions for its indent and burr. Ours, kept
fixed for the paper suite: a triangular indent 10 mm deep and a triangular burr
5 mm high, each 0.2 m wide (slopes 0.1 and 0.05) and centred at s = 0.2 m, the
middle of the 0.4 m move, which the motion reaches at t = 5 s.

| kind      | parameters (SI) [defaults]                           | delta(s)                                   |
|-----------|------------------------------------------------------|--------------------------------------------|
| flat      | -                                                    | 0                                          |
| indent    | depth_m [0.01], center_m [0.2], half_width_m [0.1]   | +depth * max(0, 1 - abs(s - center)/half_width) |
| burr      | height_m [0.005], center_m [0.2], half_width_m [0.1] | -height * max(0, 1 - abs(s - center)/half_width) |
| tilt      | slope [0.05] (dx/ds, dimensionless)                  | slope * s                                  |
| sinusoid  | amplitude_m [0.002], wavelength_m [0.1], phase_rad [0] | amplitude * sin(2 pi s / wavelength + phase) |
| step      | height_m [0.003], position_m [0.2], ramp_slope [0.1] | a ramp toward the tool from position, at ramp_slope, down to -height: -height * clip((s - position) / (height / ramp_slope), 0, 1) |

Bounds (each a ConfigError naming the field, the value and the bound): sizes (depth_m,
height_m, amplitude_m) in [0, MAX_SIZE_M] = [0, 0.05] m (the wall box is 40 mm thick and the
arm's reach along the normal a few centimetres); positions (center_m, position_m) within
[-1, 1] m; half_width_m in (0, 1] m; wavelength_m in [MIN_WAVELENGTH_M, 10] m = [0.01, 10] m
(at the motion's peak speed, about 0.2 m/s, and 500 Hz that is still about 20 control samples per
wavelength); and every surface's steepest slope |dx_e/ds| at most MAX_SLOPE = 0.5 (tilt's
slope, an indent's or burr's size / half_width, a sinusoid's 2 pi amplitude / wavelength, a
step's ramp_slope). The step is a ramp, not a jump: a wall that moves toward the tool by its
height within one control period cannot be followed by any controller (the arm's position loop
lags a moving surface by v_n / K_x, pressing k_e v_n / K_x harder, and a jump has v_n = inf); at
the default ramp_slope 0.1 a 3 mm step is 30 mm long, the slope of the paper's indent.

Each kind is one class below, registered under its ``kind`` name with
:func:`register_profile`: it owns its parameters (dataclass fields with their
defaults), their bounds (``LIMITS``), ``offset``, ``slope`` (and their array form for many
profiles at once, ``offset_array``/``slope_array``, the scalar bits, used by the vector env), its
kinks and its random draw (:meth:`WallProfile.draw`, whose ranges are data in the family YAML,
:mod:`fti_env.scenario_family`). Adding a kind is one class here plus its ranges
in ``configs/scenarios/random/*.yaml``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from fti_env.validation import ConfigError, as_float, check_keys, choice, exact, float_list

_PROFILES: dict[str, type["WallProfile"]] = {}

MAX_SIZE_M = 0.05
MAX_POSITION_M = 1.0
MAX_HALF_WIDTH_M = 1.0
MIN_WAVELENGTH_M = 0.01
MAX_WAVELENGTH_M = 10.0
MAX_SLOPE = 0.5

_SIZE = {"low": 0.0, "high": MAX_SIZE_M}
_POSITION = {"low": -MAX_POSITION_M, "high": MAX_POSITION_M}


def register_profile(cls: type["WallProfile"]) -> type["WallProfile"]:
    """Class decorator: make ``cls`` the profile of kind ``cls.kind``."""
    if cls.kind in _PROFILES:
        raise ValueError(f"wall profile kind {cls.kind!r} is registered twice")
    _PROFILES[cls.kind] = cls
    return cls


def profile_kinds() -> tuple[str, ...]:
    """The registered profile kinds, in registration order."""
    return tuple(_PROFILES)


def profile_class(kind: Any, field_name: str = "wall.profile.kind") -> type["WallProfile"]:
    """The class of a kind; an unknown kind is a ConfigError naming the registered ones."""
    return _PROFILES[choice(field_name, kind, list(_PROFILES))]


@dataclass(frozen=True)
class WallProfile:
    """A surface profile; ``offset(s)`` is delta(s) in m, ``slope(s)`` its derivative.

    Subclasses are frozen dataclasses whose fields are the kind's parameters (SI,
    with their defaults); ``LIMITS`` maps a parameter to the bounds
    :func:`fti_env.validation.as_float` checks (``low``, ``high``, ``low_inclusive``).
    """

    kind: ClassVar[str] = ""
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {}

    # ------------------------------------------------------------------ config
    @classmethod
    def from_config(cls, cfg: Any, field_name: str = "wall.profile") -> "WallProfile":
        """Build from ``{kind: ..., <params>}``; unspecified params take the documented defaults."""
        if cfg is None:
            cfg = {"kind": "flat"}
        if not isinstance(cfg, Mapping) or "kind" not in cfg:
            raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(profile_kinds())})")
        kind_cls = profile_class(cfg["kind"], f"{field_name}.kind")
        raw = check_keys(field_name, cfg, ["kind", *kind_cls.param_names()])
        raw.pop("kind")
        attrs = kind_cls._attrs()
        params = {attrs[key]: as_float(f"{field_name}.{key}", value, **kind_cls.LIMITS.get(attrs[key], {}))
                  for key, value in raw.items()}
        profile = kind_cls(**params)
        profile.check(field_name)
        return profile

    @classmethod
    def _attrs(cls) -> dict[str, str]:
        """Config key -> dataclass field (they differ where the field's metadata names a ``key``)."""
        return {f.metadata.get("key", f.name): f.name for f in dataclasses.fields(cls)}

    @classmethod
    def param_names(cls) -> tuple[str, ...]:
        """The kind's parameters as the config names them, in declaration order."""
        return tuple(cls._attrs())

    def check(self, field_name: str) -> None:
        """Checks across parameters: the steepest slope within MAX_SLOPE."""
        steepest = self.max_abs_slope()
        if steepest > MAX_SLOPE:
            raise ConfigError(f"{field_name}: the {self.kind!r} surface's steepest slope |dx_e/ds| is "
                              f"{exact(steepest)} ({self._slope_formula()}), above the bound {exact(MAX_SLOPE)}")

    def _slope_formula(self) -> str:
        return "slope"

    @property
    def params(self) -> dict[str, float]:
        return {key: getattr(self, attr) for key, attr in self._attrs().items()}

    def to_config(self) -> dict:
        return {"kind": self.kind, **self.params}

    # ------------------------------------------------------------------ random draw
    @classmethod
    def parse_ranges(cls, cfg: Any, field_name: str) -> dict[str, tuple[float, float] | float]:
        """Draw ranges from a family file: ``{param: [low, high]}`` (uniform) or ``{param: value}`` (fixed).

        A parameter left out keeps the kind's default.
        """
        cfg = check_keys(field_name, {} if cfg is None else cfg, cls.param_names())
        out: dict[str, tuple[float, float] | float] = {}
        for key, value in cfg.items():
            name = f"{field_name}.{key}"
            if isinstance(value, (list, tuple)):
                lo, hi = float_list(name, value, length=2)
                if hi < lo:
                    raise ConfigError(f"{name}: expected [low, high] with low <= high, got {[lo, hi]}")
                out[key] = (lo, hi)
            else:
                out[key] = as_float(name, value)
        return out

    @classmethod
    def draw(cls, ranges: Mapping[str, tuple[float, float] | float], rng: np.random.Generator) -> dict:
        """A profile config drawn from ``ranges`` (as :meth:`parse_ranges` returns): each ranged
        parameter uniform in its range, in the order of the class's fields."""
        cfg: dict[str, Any] = {"kind": cls.kind}
        for name in cls.param_names():
            if name in ranges:
                r = ranges[name]
                cfg[name] = rng.uniform(*r) if isinstance(r, tuple) else r
        return cfg

    # ------------------------------------------------------------------ geometry
    def offset(self, s: float) -> float:
        """delta(s) in m: the surface's displacement along +x at distance s along the wall."""
        raise NotImplementedError

    def slope(self, s: float) -> float:
        """d delta / ds (dimensionless); one-sided (right) at kinks."""
        raise NotImplementedError

    def kinks(self) -> tuple[float, ...]:
        """Distances s (m) where delta(s) or its slope is not smooth, in increasing order."""
        return ()

    # ------------------------------------------------------------------ many profiles of one kind at once
    #: whether the kind has the array form below (a kind without it is evaluated profile by profile)
    ARRAY_FORM: ClassVar[bool] = False

    def array_params(self) -> tuple[float, ...]:
        """The numbers :meth:`offset_array` and :meth:`slope_array` read, one row per profile."""
        raise NotImplementedError

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        """``offset`` of m profiles of this kind at once: ``p`` (m, k) their :meth:`array_params` rows,
        ``s`` (m,) one distance each. The scalar method is the reference: the same IEEE operations in the
        same order, so the same bits (``tests/test_wall.py`` checks it on dense inputs and the kinks)."""
        raise NotImplementedError

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        """``slope`` of m profiles of this kind at once (as :meth:`offset_array`)."""
        raise NotImplementedError

    def disturbance_positions_m(self) -> tuple[float, ...]:
        """Distances s (m) where the surface steps toward or away from the tool: crossing one is an event
        after which the harness allows the force a transient (:mod:`fti.metrics`). None by default."""
        return ()

    def max_abs_slope(self) -> float:
        """max over all s of |d delta / ds|."""
        raise NotImplementedError

    def max_abs_offset_m(self, length_m: float) -> float:
        """max over s in [0, length_m] of |delta(s)| (m). Exact for the piecewise-linear kinds
        (the maximum is at an end or a kink); the sinusoid overrides it."""
        points = [0.0, length_m, *(k for k in self.kinks() if 0.0 < k < length_m)]
        return max(abs(self.offset(p)) for p in points)


@register_profile
@dataclass(frozen=True)
class Flat(WallProfile):
    kind: ClassVar[str] = "flat"

    def offset(self, s: float) -> float:
        return 0.0

    def slope(self, s: float) -> float:
        return 0.0

    def max_abs_slope(self) -> float:
        return 0.0

    ARRAY_FORM: ClassVar[bool] = True

    def array_params(self) -> tuple[float, ...]:
        return ()

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return np.zeros(len(s))

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return np.zeros(len(s))


def triangle_offset(amplitude_m, center_m: Any, half_width_m: Any, s: np.ndarray) -> np.ndarray:
    """``amplitude_m * max(0, 1 - |s - center_m| / half_width_m)`` elementwise (parameters scalars or one per
    element of ``s``): the triangle of the indent and burr here and of the 3-D burr and indent features
    (:mod:`fti_env.surfaces.features`), each passing its own signed amplitude."""
    u = 1.0 - np.abs(s - center_m) / half_width_m
    return amplitude_m * np.where(u > 0.0, u, 0.0)  # Python's max(0.0, u): u only where u > 0.0


def triangle_slope(amplitude_m, center_m: Any, half_width_m: Any, s: np.ndarray) -> np.ndarray:
    """d/ds of :func:`triangle_offset`, right-sided at the centre, 0 from the feet on."""
    d = s - center_m
    return np.where(np.abs(d) >= half_width_m, 0.0, -amplitude_m / half_width_m * np.where(d >= 0, 1.0, -1.0))


class _Triangle(WallProfile):
    """A triangular bump of signed amplitude ``_amplitude_m`` over center_m +- half_width_m
    (the subclasses declare the fields, so each keeps its own order)."""

    center_m: float
    half_width_m: float
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {
        "half_width_m": {"low": 0.0, "low_inclusive": False, "high": MAX_HALF_WIDTH_M},
        "depth_m": _SIZE, "height_m": _SIZE, "center_m": _POSITION,
    }

    @property
    def _amplitude_m(self) -> float:
        raise NotImplementedError

    def offset(self, s: float) -> float:
        return self._amplitude_m * max(0.0, 1.0 - abs(s - self.center_m) / self.half_width_m)

    def slope(self, s: float) -> float:
        d = s - self.center_m
        if abs(d) >= self.half_width_m:
            return 0.0
        return -self._amplitude_m / self.half_width_m * (1.0 if d >= 0 else -1.0)

    def kinks(self) -> tuple[float, ...]:
        return (self.center_m - self.half_width_m, self.center_m, self.center_m + self.half_width_m)

    def max_abs_slope(self) -> float:
        return abs(self._amplitude_m) / self.half_width_m

    def _slope_formula(self) -> str:
        return "size / half_width_m"

    ARRAY_FORM: ClassVar[bool] = True

    def array_params(self) -> tuple[float, ...]:
        return (self._amplitude_m, self.center_m, self.half_width_m)

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return triangle_offset(p[:, 0], p[:, 1], p[:, 2], s)

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return triangle_slope(p[:, 0], p[:, 1], p[:, 2], s)


@register_profile
@dataclass(frozen=True)
class Indent(_Triangle):
    kind: ClassVar[str] = "indent"
    depth_m: float = 0.010
    center_m: float = 0.2
    half_width_m: float = 0.1

    @property
    def _amplitude_m(self) -> float:
        return self.depth_m


@register_profile
@dataclass(frozen=True)
class Burr(_Triangle):
    kind: ClassVar[str] = "burr"
    height_m: float = 0.005
    center_m: float = 0.2
    half_width_m: float = 0.1

    @property
    def _amplitude_m(self) -> float:
        return -self.height_m


@register_profile
@dataclass(frozen=True)
class Tilt(WallProfile):
    """A plane at a constant slope; its parameter is ``slope`` in the config (field ``gradient``,
    since ``slope(s)`` is the method every profile has)."""

    kind: ClassVar[str] = "tilt"
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {"gradient": {"low": -MAX_SLOPE, "high": MAX_SLOPE}}
    gradient: float = dataclasses.field(default=0.05, metadata={"key": "slope"})

    def offset(self, s: float) -> float:
        return self.gradient * s

    def slope(self, s: float) -> float:
        return self.gradient

    def max_abs_slope(self) -> float:
        return abs(self.gradient)

    ARRAY_FORM: ClassVar[bool] = True

    def array_params(self) -> tuple[float, ...]:
        return (self.gradient,)

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return p[:, 0] * s

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        return p[:, 0].copy()


@register_profile
@dataclass(frozen=True)
class Sinusoid(WallProfile):
    kind: ClassVar[str] = "sinusoid"
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {
        "amplitude_m": _SIZE, "wavelength_m": {"low": MIN_WAVELENGTH_M, "high": MAX_WAVELENGTH_M}}
    amplitude_m: float = 0.002
    wavelength_m: float = 0.1
    phase_rad: float = 0.0

    def offset(self, s: float) -> float:
        return self.amplitude_m * math.sin(2.0 * math.pi * s / self.wavelength_m + self.phase_rad)

    def slope(self, s: float) -> float:
        w = self.wavelength_m
        return self.amplitude_m * 2.0 * math.pi / w * math.cos(2.0 * math.pi * s / w + self.phase_rad)

    def max_abs_slope(self) -> float:
        return 2.0 * math.pi * self.amplitude_m / self.wavelength_m

    def _slope_formula(self) -> str:
        return "2 pi amplitude_m / wavelength_m"

    ARRAY_FORM: ClassVar[bool] = True

    def array_params(self) -> tuple[float, ...]:
        return (self.amplitude_m, self.wavelength_m, self.phase_rad)

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        u = 2.0 * math.pi * s / p[:, 1] + p[:, 2]
        return p[:, 0] * np.fromiter(map(math.sin, u.tolist()), float, len(u))  # libm's sin (numpy's may differ)

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        w = p[:, 1]
        u = 2.0 * math.pi * s / w + p[:, 2]
        return p[:, 0] * 2.0 * math.pi / w * np.fromiter(map(math.cos, u.tolist()), float, len(u))

    def max_abs_offset_m(self, length_m: float) -> float:
        # |sin u| peaks at u = pi/2 + k pi; u runs over [phase, phase + 2 pi length / wavelength]
        u_lo = self.phase_rad
        u_hi = u_lo + 2.0 * math.pi * length_m / self.wavelength_m
        first_peak = math.pi / 2 + math.ceil((u_lo - math.pi / 2) / math.pi) * math.pi
        if first_peak <= u_hi:
            return self.amplitude_m
        return max(abs(self.offset(0.0)), abs(self.offset(length_m)))


@register_profile
@dataclass(frozen=True)
class Step(WallProfile):
    """A step of ``height_m`` toward the tool, a ramp from ``position_m`` at ``ramp_slope`` (see the
    module docstring for why it is not a jump)."""

    kind: ClassVar[str] = "step"
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {
        "height_m": _SIZE, "position_m": _POSITION,
        "ramp_slope": {"low": 0.0, "low_inclusive": False, "high": MAX_SLOPE}}
    height_m: float = 0.003
    position_m: float = 0.2
    ramp_slope: float = 0.1

    @property
    def ramp_length_m(self) -> float:
        return self.height_m / self.ramp_slope

    def offset(self, s: float) -> float:
        if s <= self.position_m or self.height_m == 0.0:
            return 0.0
        return -self.height_m * min(1.0, (s - self.position_m) / self.ramp_length_m)

    def slope(self, s: float) -> float:
        if self.height_m == 0.0 or not self.position_m <= s < self.position_m + self.ramp_length_m:
            return 0.0
        return -self.ramp_slope

    def kinks(self) -> tuple[float, ...]:
        return () if self.height_m == 0.0 else (self.position_m, self.position_m + self.ramp_length_m)

    def disturbance_positions_m(self) -> tuple[float, ...]:
        return () if self.height_m == 0.0 else (self.position_m,)

    def max_abs_slope(self) -> float:
        return 0.0 if self.height_m == 0.0 else self.ramp_slope

    ARRAY_FORM: ClassVar[bool] = True

    def array_params(self) -> tuple[float, ...]:
        return (self.height_m, self.position_m, self.ramp_slope, self.ramp_length_m)

    @staticmethod
    def offset_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        h, pos = p[:, 0], p[:, 1]
        with np.errstate(divide="ignore", invalid="ignore"):  # a zero height: no ramp (masked below)
            u = (s - pos) / p[:, 3]
        ramp = -h * np.where(u < 1.0, u, 1.0)  # Python's min(1.0, u): u only where u < 1.0
        return np.where((s <= pos) | (h == 0.0), 0.0, ramp)

    @staticmethod
    def slope_array(p: np.ndarray, s: np.ndarray) -> np.ndarray:
        h, pos = p[:, 0], p[:, 1]
        on = (pos <= s) & (s < pos + p[:, 3])
        return np.where((h == 0.0) | ~on, 0.0, -p[:, 2])
