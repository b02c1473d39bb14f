"""The nominal and the true surface: the part the drawing shows and the part that is there.

The true surface is the nominal one with three errors, applied in this order:
1. curvature: the radius of a cylinder or sphere times ``curvature_scale``, the heights of a freeform
   times it (a plane has none); the surface still passes through its local origin with the same normal;
2. tilt: a rotation by ``tilt_rad`` about ``tilt_axis`` (a unit vector in the nominal tangent plane at
   the local origin) through the world point ``pivot_m``;
3. offset: a translation by ``offset_m`` along the nominal normal at the local origin (positive
   toward the tool, so the true part stands proud of the drawing).
Features ride on the true base unchanged. The errors are rigid placement errors plus one shape error,
what a fixture and a machining tolerance give; a pivot at the nominal origin makes the true surface's
offset there exactly ``offset_m``.

:func:`draw_error` draws the four numbers from a numpy Generator in a fixed order (offset, tilt,
tilt azimuth, curvature scale), always all four, so the stream never depends on the surface kind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from fti_env.surfaces.analytic import Plane, _Round
from fti_env.surfaces.base import TOOL_RADIUS_M, Surface
from fti_env.surfaces.features import Featured, check_features
from fti_env.surfaces.freeform import Freeform
from fti_env.surfaces.pose import parse_point
from fti_env.validation import ConfigError, as_float, check_keys, float_list

#: bounds of the ranges a family may ask for (the issue's ~15 mm and ~10 degrees, with room for a wider test family)
MAX_OFFSET_M = 0.03
MAX_TILT_RAD = math.radians(20.0)
MIN_CURVATURE_SCALE = 0.5
MAX_CURVATURE_SCALE = 2.0


@dataclass(frozen=True, eq=False)
class SurfaceError:
    """One draw of the errors (world frame, SI)."""

    offset_m: float
    tilt_rad: float
    tilt_axis: np.ndarray
    pivot_m: np.ndarray
    curvature_scale: float

    def to_info(self) -> dict:
        return {"offset_m": self.offset_m, "tilt_rad": self.tilt_rad, "tilt_axis": self.tilt_axis.tolist(),
                "pivot_m": self.pivot_m.tolist(), "curvature_scale": self.curvature_scale}


@dataclass(frozen=True)
class ErrorRanges:
    """Uniform ranges [low, high] of the errors; a fixed value is low == high."""

    offset_m: tuple[float, float] = (0.0, 0.0)
    tilt_rad: tuple[float, float] = (0.0, 0.0)
    curvature_scale: tuple[float, float] = (1.0, 1.0)

    LIMITS = {"offset_m": (-MAX_OFFSET_M, MAX_OFFSET_M), "tilt_rad": (0.0, MAX_TILT_RAD),
              "curvature_scale": (MIN_CURVATURE_SCALE, MAX_CURVATURE_SCALE)}

    @classmethod
    def from_config(cls, cfg: Any, field_name: str = "surface_error") -> "ErrorRanges":
        """``{offset_m: [lo, hi] | value, tilt_rad: [lo, hi] | value, curvature_scale: [lo, hi] | value}``;
        a key left out is no error of that kind."""
        cfg = check_keys(field_name, {} if cfg is None else cfg, list(cls.LIMITS))
        out = {}
        for key, value in cfg.items():
            name = f"{field_name}.{key}"
            low, high = cls.LIMITS[key]
            if isinstance(value, (list, tuple)):
                lo, hi = float_list(name, value, length=2)
                if hi < lo:
                    raise ConfigError(f"{name}: expected [low, high] with low <= high, got {[lo, hi]}")
            else:
                lo = hi = as_float(name, value)
            as_float(f"{name}[0]", lo, low=low, high=high)
            as_float(f"{name}[1]", hi, low=low, high=high)
            out[key] = (lo, hi)
        return cls(**out)

    def to_config(self) -> dict:
        return {"offset_m": list(self.offset_m), "tilt_rad": list(self.tilt_rad),
                "curvature_scale": list(self.curvature_scale)}


def true_surface(nominal: Surface, error: SurfaceError) -> Surface:
    """The nominal surface with ``error`` applied (curvature, then tilt, then offset)."""
    pose = nominal.pose
    turned = pose.moved(Rotation.from_rotvec(error.tilt_rad * np.asarray(error.tilt_axis, float)), error.pivot_m,
                        error.offset_m * pose.normal)
    return nominal.scaled(error.curvature_scale).with_pose(turned)


def _base(surface: Surface) -> Surface:
    return surface.base if isinstance(surface, Featured) else surface


def check_ranges(nominal: Surface, ranges: ErrorRanges, field_name: str = "surface_error",
                 tool_radius_m: float = TOOL_RADIUS_M) -> None:
    """Refuse a curvature range whose worst case breaks the nominal kind's bounds, before any draw: a
    concave radius times the low scale must still exceed the tool radius, a freeform's curvature
    bound times the high scale must stay within its bound, and the features must still fit the most
    curved base the range allows."""
    base = _base(nominal)
    lo, hi = ranges.curvature_scale
    if isinstance(base, _Round) and base.sigma < 0 and base.radius_m * lo <= tool_radius_m:
        raise ConfigError(f"{field_name}.curvature_scale: the low scale {lo:g} makes the concave radius "
                          f"{base.radius_m * lo:g} m, not above the tool radius {tool_radius_m:g} m")
    if isinstance(base, Freeform):
        base.scaled(hi).check(f"{field_name}.curvature_scale (high {hi:g})", tool_radius_m)
    if isinstance(nominal, Featured):  # the most curved base the range allows, under the same features
        worst = base.scaled(hi) if isinstance(base, Freeform) else base.scaled(lo)
        check_features(worst, nominal.features, f"{field_name}.curvature_scale ([{lo:g}, {hi:g}])", tool_radius_m)


def draw_error(ranges: ErrorRanges, rng: np.random.Generator, nominal: Surface, pivot_m: Any = None) -> SurfaceError:
    """One error drawn uniformly in ``ranges``: offset, tilt angle, tilt azimuth in [0, 2 pi) about the
    nominal normal (from the local x axis), curvature scale, in that order. ``pivot_m`` defaults to the
    nominal pose's position."""
    offset = float(rng.uniform(*ranges.offset_m))
    tilt = float(rng.uniform(*ranges.tilt_rad))
    azimuth = float(rng.uniform(0.0, 2.0 * math.pi))
    scale = float(rng.uniform(*ranges.curvature_scale))
    m = nominal.pose.matrix
    axis = math.cos(azimuth) * m[:, 0] + math.sin(azimuth) * m[:, 1]
    pivot = nominal.pose.position_m.copy() if pivot_m is None else parse_point("pivot_m", list(pivot_m))
    return SurfaceError(offset, tilt, axis, pivot, 1.0 if isinstance(_base(nominal), Plane) else scale)


def draw_true_surface(nominal: Surface, ranges: ErrorRanges, rng: np.random.Generator, pivot_m: Any = None,
                      tool_radius_m: float = TOOL_RADIUS_M) -> tuple[Surface, SurfaceError]:
    """The true surface of one draw, and the draw."""
    check_ranges(nominal, ranges, tool_radius_m=tool_radius_m)
    error = draw_error(ranges, rng, nominal, pivot_m)
    return true_surface(nominal, error), error
