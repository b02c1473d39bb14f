"""Features: burr, indent, step edge and texture, as perturbations of any kind along its normal.

A feature is a profile delta(s) (m, positive toward the tool, i.e. along the outward normal) of one
surface coordinate s = cos(direction_rad) u + sin(direction_rad) v, where (u, v) are the base kind's
surface coordinates (arc-length-like, listed per kind in :mod:`fti_env.surfaces`). The featured surface
is the base surface moved by the sum of the deltas along its normal: ``x' = x + delta(s(x)) n(x)``.

The parameters and shapes are those of :mod:`fti_env.wall_profile` (same names, defaults and bounds),
each with the sign that points it toward the tool as there: a burr rises toward the tool, an indent
sinks away, a step rises toward the tool as a ramp of bounded slope. ``texture`` is
``amplitude_m sin(2 pi s / wavelength_m + phase_rad)`` toward the tool.

| kind    | parameters (SI) [defaults]                                    | delta(s)                                        |
|---------|---------------------------------------------------------------|-------------------------------------------------|
| burr    | height_m [0.005], center_m [0.2], half_width_m [0.1]          | +height max(0, 1 - abs(s - center) / half_width) |
| indent  | depth_m [0.01], center_m [0.2], half_width_m [0.1]            | -depth max(0, 1 - abs(s - center) / half_width)  |
| step    | height_m [0.003], position_m [0.2], ramp_slope [0.1]          | +height clip((s - position) / (height / ramp_slope), 0, 1) |
| texture | amplitude_m [0.002], wavelength_m [0.1], phase_rad [0]        | amplitude sin(2 pi s / wavelength + phase)      |

and every kind has ``direction_rad`` [0]. Bounds: those of :mod:`fti_env.wall_profile` (sizes within
[0, 0.05] m, positions within [-1, 1] m, half widths in (0, 1] m, wavelengths in [0.01, 10] m), the sum
of the features' steepest slopes at most its MAX_SLOPE = 0.5, and a texture's curvature
amplitude (2 pi / wavelength)^2 at most 1 / the tool radius (the tool sphere must fit its troughs), and
the sum of the features' largest |delta| times the base's largest curvature at most 0.5.

How the answers are computed (the implicit function F(q) = sd_base(q) - delta(s(q)), whose zero set is
the featured surface, s(q) read at the base's closest point):
- normal: grad F / |grad F| = (n - sum delta'(s) grad s) / sqrt(1 + |sum delta' grad s|^2), grad s taken at
  the featured point (height delta over the base; along each principal direction the base's surface
  gradient divided by 1 + delta k_i): this accounts for the feature's slope exactly;
- signed distance: F / |grad F|, the distance to the featured surface's tangent plane at the point
  over the base's closest point, and the closest point ``q - sd * normal``. Exact on a plane where
  the perpendicular's foot lies on the same linear piece of the feature (burr, indent, step away
  from their kinks); otherwise first order (errors of order sd^2 times the curvature);
  Measured on a plane against the exact polyline distance, at a height d over the profile: the paper's
  burr (5 mm over 0.1 m, slope 0.05) 1.2 um at d = 1 mm and 13 um at d = 10 mm (the tool's radius);
  a slope-0.5 step or burr about 0.1 d (0.1 mm at 1 mm, 1.05 mm at 10 mm), all of it within about
  d * slope of a kink, where the exact closest point jumps to the kink's edge;
- curvature: the base's at height delta (k_i / (1 + delta k_i)) plus the feature's own -delta'' |grad s|^2
  along s over |grad F|^3, combined in the tangent plane (first order in the slope). Burr, indent and
  step are piecewise linear: at their kinks the slope is one-sided (the right one) and the curvature
  infinite (not reported).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from fti_env import wall_profile
from fti_env.surfaces.base import LocalGeometry, Surface, cross, dot, vec
from fti_env.surfaces.pose import Pose
from fti_env.validation import ConfigError, as_float, check_keys, choice

MAX_SLOPE = wall_profile.MAX_SLOPE
#: bound on (sum of the features' max |delta|) x (the base's max |curvature|)
MAX_OFFSET_CURVATURE = 0.5
_DIRECTION = {"low": -2.0 * math.pi, "high": 2.0 * math.pi}

_FEATURES: dict[str, type["Feature"]] = {}


def _register(cls):
    _FEATURES[cls.kind] = cls
    return cls


def feature_kinds() -> tuple[str, ...]:
    return tuple(_FEATURES)


@dataclass(frozen=True)
class Feature:
    """A profile delta(s) along ``direction_rad`` in the base's (u, v); subclasses give ``profile``."""

    kind: ClassVar[str] = ""
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {}

    def profile(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """delta(s) (m), delta'(s) and delta''(s) (1/m) at each s (N,); slopes right-sided at kinks."""
        raise NotImplementedError

    def max_abs_slope(self) -> float:
        raise NotImplementedError

    def max_curvature_1_per_m(self) -> float:
        """max |delta''| (0 for the piecewise-linear kinds, whose kinks are not counted)."""
        return 0.0

    def max_abs_offset_m(self) -> float:
        """max |delta|."""
        raise NotImplementedError

    @classmethod
    def from_config(cls, cfg: Any, field_name: str) -> "Feature":
        if not isinstance(cfg, Mapping) or "kind" not in cfg:
            raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(_FEATURES)})")
        kind_cls = _FEATURES[choice(f"{field_name}.kind", cfg["kind"], list(_FEATURES))]
        names = [f.name for f in dataclasses.fields(kind_cls)]
        raw = check_keys(field_name, cfg, ["kind", *names])
        raw.pop("kind")
        limits = {**kind_cls.LIMITS, "direction_rad": _DIRECTION}
        return kind_cls(**{k: as_float(f"{field_name}.{k}", v, **limits.get(k, {})) for k, v in raw.items()})

    def to_config(self) -> dict:
        return {"kind": self.kind, **dataclasses.asdict(self)}


class _Triangle(Feature):
    """A triangle of signed amplitude over center_m +- half_width_m (the wall's, with the bounds of its
    burr and indent)."""

    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = wall_profile.Burr.LIMITS

    @property
    def amplitude_m(self) -> float:
        raise NotImplementedError

    def profile(self, s):
        shape = (self.amplitude_m, self.center_m, self.half_width_m, s)
        return wall_profile.triangle_offset(*shape), wall_profile.triangle_slope(*shape), np.zeros_like(s)

    def max_abs_slope(self) -> float:
        return abs(self.amplitude_m) / self.half_width_m

    def max_abs_offset_m(self) -> float:
        return abs(self.amplitude_m)


@_register
@dataclass(frozen=True)
class Burr(_Triangle):
    kind: ClassVar[str] = "burr"
    height_m: float = wall_profile.Burr.height_m
    center_m: float = wall_profile.Burr.center_m
    half_width_m: float = wall_profile.Burr.half_width_m
    direction_rad: float = 0.0

    @property
    def amplitude_m(self) -> float:
        return self.height_m


@_register
@dataclass(frozen=True)
class Indent(_Triangle):
    kind: ClassVar[str] = "indent"
    depth_m: float = wall_profile.Indent.depth_m
    center_m: float = wall_profile.Indent.center_m
    half_width_m: float = wall_profile.Indent.half_width_m
    direction_rad: float = 0.0

    @property
    def amplitude_m(self) -> float:
        return -self.depth_m


@_register
@dataclass(frozen=True)
class Step(Feature):
    kind: ClassVar[str] = "step"
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = wall_profile.Step.LIMITS
    height_m: float = wall_profile.Step.height_m
    position_m: float = wall_profile.Step.position_m
    ramp_slope: float = wall_profile.Step.ramp_slope
    direction_rad: float = 0.0

    def profile(self, s):
        if self.height_m == 0.0:
            return np.zeros_like(s), np.zeros_like(s), np.zeros_like(s)
        length = self.height_m / self.ramp_slope
        u = (s - self.position_m) / length
        on = (u >= 0.0) & (u < 1.0)
        return self.height_m * np.clip(u, 0.0, 1.0), np.where(on, self.ramp_slope, 0.0), np.zeros_like(s)

    def max_abs_slope(self) -> float:
        return 0.0 if self.height_m == 0.0 else self.ramp_slope

    def max_abs_offset_m(self) -> float:
        return self.height_m


@_register
@dataclass(frozen=True)
class Texture(Feature):
    kind: ClassVar[str] = "texture"
    LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = wall_profile.Sinusoid.LIMITS
    amplitude_m: float = wall_profile.Sinusoid.amplitude_m
    wavelength_m: float = wall_profile.Sinusoid.wavelength_m
    phase_rad: float = wall_profile.Sinusoid.phase_rad
    direction_rad: float = 0.0

    def profile(self, s):
        k = 2.0 * math.pi / self.wavelength_m
        arg = k * s + self.phase_rad
        sin, cos = np.sin(arg), np.cos(arg)
        return self.amplitude_m * sin, self.amplitude_m * k * cos, -self.amplitude_m * k * k * sin

    def max_abs_slope(self) -> float:
        return 2.0 * math.pi * self.amplitude_m / self.wavelength_m

    def max_curvature_1_per_m(self) -> float:
        return self.amplitude_m * (2.0 * math.pi / self.wavelength_m) ** 2

    def max_abs_offset_m(self) -> float:
        return self.amplitude_m


def check_features(base: Surface, features: tuple[Feature, ...], field_name: str, tool_radius_m: float) -> None:
    """The bounds across features: the sum of steepest slopes, each texture's trough curvature, and their
    offset against the base's curvature (a base bent to radius R takes features well under R:
    sum max|delta| * max|k| <= MAX_OFFSET_CURVATURE, so the offset surface keeps its orientation)."""
    offset = sum(f.max_abs_offset_m() for f in features)
    product = offset * base.max_abs_curvature_1_per_m()
    if product > MAX_OFFSET_CURVATURE:
        raise ConfigError(f"{field_name}: the features' largest offsets sum to {offset:g} m; times the base's "
                          f"largest curvature {base.max_abs_curvature_1_per_m():g} 1/m that is {product:g}, "
                          f"above the bound {MAX_OFFSET_CURVATURE:g}")
    total = sum(f.max_abs_slope() for f in features)
    if total > MAX_SLOPE:
        raise ConfigError(f"{field_name}: the features' steepest slopes sum to {total:g}, "
                          f"above the bound {MAX_SLOPE:g}")
    for i, f in enumerate(features):
        k = f.max_curvature_1_per_m()
        if k > 1.0 / tool_radius_m:
            raise ConfigError(f"{field_name}[{i}]: the {f.kind}'s curvature amplitude_m (2 pi / wavelength_m)^2 is "
                              f"{k:g} 1/m, above 1 / tool radius = {1.0 / tool_radius_m:g} 1/m")


@dataclass(frozen=True, eq=False)
class Featured(Surface):
    """A base surface with features (see the module docstring for what is exact and what first order)."""

    base: Surface
    features: tuple[Feature, ...]

    @property
    def kind(self) -> str:  # type: ignore[override]
        return self.base.kind

    @property
    def pose(self) -> Pose:  # type: ignore[override]
        return self.base.pose

    def _coordinates(self, g: LocalGeometry, f: Feature) -> tuple[np.ndarray, np.ndarray]:
        c, s = math.cos(f.direction_rad), math.sin(f.direction_rad)
        return c * g.u + s * g.v, c * g.grad_u + s * g.grad_v

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        g = self.base.local_geometry(q)
        d2 = cross(g.normal, g.d1)
        coordinates = [self._coordinates(g, f) for f in self.features]
        jets = [(f.profile(s), grad_s) for f, (s, grad_s) in zip(self.features, coordinates)]
        delta = np.zeros(len(q))
        for (dl, _, _), _ in jets:
            delta = delta + dl
        # the base's surface gradient at the featured point, height delta over the base
        f1, f2 = 1.0 / (1.0 + delta * g.k1), 1.0 / (1.0 + delta * g.k2)
        t1, t2 = np.zeros(len(q)), np.zeros(len(q))  # sum of delta' grad s in (d1, d2)
        s11, s12, s22 = g.k1 * f1, np.zeros(len(q)), g.k2 * f2  # the shape operator in (d1, d2), before the slope
        for (_, slope, second), grad_s in jets:
            g1, g2 = dot(grad_s, g.d1) * f1, dot(grad_s, d2) * f2
            t1, t2 = t1 + slope * g1, t2 + slope * g2
            s11, s12, s22 = s11 - second * g1 * g1, s12 - second * g1 * g2, s22 - second * g2 * g2
        norm = np.sqrt(1.0 + t1 * t1 + t2 * t2)
        normal = (g.normal - t1[:, None] * g.d1 - t2[:, None] * d2) / norm[:, None]
        sd = (g.sd - delta) / norm
        closest = q - sd[:, None] * normal
        cube = norm * norm * norm
        k1, k2, e1, e2 = _eig2(s11 / cube, s12 / cube, s22 / cube)
        d1 = e1[:, None] * g.d1 + e2[:, None] * d2
        d1 = d1 - dot(d1, normal)[:, None] * normal
        d1 = d1 / np.sqrt(dot(d1, d1))[:, None]
        return LocalGeometry(closest, normal, sd, k1, k2, d1, g.u, g.v, g.grad_u, g.grad_v)

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The base's height plus the features' delta over it, projected on local z (first order)."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        z = self.base.local_height_m(x, y)
        flat = vec(x.ravel(), y.ravel(), np.nan_to_num(z.ravel()))
        g = self.base.local_geometry(flat)
        delta = np.zeros(len(flat))
        for f in self.features:
            delta = delta + f.profile(self._coordinates(g, f)[0])[0]
        return z + (delta / g.normal[:, 2]).reshape(z.shape)

    def scaled(self, curvature_scale: float) -> "Featured":
        return Featured(self.base.scaled(curvature_scale), self.features)

    def with_pose(self, pose: Pose) -> "Featured":
        return Featured(self.base.with_pose(pose), self.features)

    def max_abs_curvature_1_per_m(self) -> float:
        return self.base.max_abs_curvature_1_per_m() + sum(f.max_curvature_1_per_m() for f in self.features)

    def to_config(self) -> dict:
        return {**self.base.to_config(), "features": [f.to_config() for f in self.features]}


def _eig2(a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """Eigenvalues k1 >= k2 of the symmetric [[a, b], [b, c]] per row, and a unit eigenvector (e1, e2) of k1."""
    m = 0.5 * (a + c)
    r = np.hypot(0.5 * (a - c), b)
    k1, k2 = m + r, m - r
    p1, p2 = b, k1 - a
    q1, q2 = k1 - c, b
    use_p = p1 * p1 + p2 * p2 >= q1 * q1 + q2 * q2
    e1, e2 = np.where(use_p, p1, q1), np.where(use_p, p2, q2)
    length = np.sqrt(e1 * e1 + e2 * e2)
    none = length <= 1e-300
    safe = np.where(none, 1.0, length)
    return k1, k2, np.where(none, 1.0, e1 / safe), np.where(none, 0.0, e2 / safe)
