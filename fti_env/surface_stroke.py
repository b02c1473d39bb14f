"""The stroke: the path the tool should follow on the nominal surface, and its timing.

A stroke is a curve in the nominal surface's local plane (the (x, y) of its pose, :mod:`fti_env.surfaces`),
parametrised by its length s along that plane, lifted onto the nominal surface by the surface's local
height (``Surface.local_height_m``): the path point is ``pose.to_world((x(s), y(s), h(x(s), y(s))))``. On a
plane s is the arc length; on a curved kind the lifted curve is longer by the factor
``sqrt(1 + |grad h|^2)`` (at most 1 + slope^2 / 2).

| kind     | keys (SI) [defaults]                                        | curve in the local plane |
|----------|-------------------------------------------------------------|--------------------------|
| straight | length_m                                                    | from start_m along direction_rad |
| arc      | length_m, radius_m [0.15]                                   | a circle of radius_m turning left, tangent to direction_rad at the start |
| raster   | length_m (of one pass), passes [3], pitch_m [0.03]          | passes along direction_rad, each next one pitch_m to the left, joined by half circles of radius pitch_m / 2 |

Every kind has ``start_m: [x, y]`` [0, 0] (the start in the local plane), ``direction_rad`` [0] (from the
local x axis), ``speed_m_s`` (the peak speed of the minimum-jerk time law, :mod:`fti_env.motion`) and
``start_s`` [0.5] (when the motion starts); it ends at ``start_s + 1.875 total_length / speed_m_s``.
Bounds: length_m in (0, 0.4] m, radius_m in [0.05, 2] m, passes 1..8, pitch_m in [0.01, 0.1] m, total length
at most 1 m, speed_m_s in (0, 0.5] m/s, start_m within 0.3 m of the origin.

The path is tabulated once per episode on the control grid (:func:`tabulate`): point, unit tangent,
outward unit normal of the nominal surface, and the speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fti_env.motion import Motion
from fti_env.motion import on_grid as motion_on_grid
from fti_env.surfaces import Surface
from fti_env.validation import (
    ConfigError,
    as_float,
    as_int,
    check_keys,
    choice,
    float_list,
)

STROKE_KINDS = ("straight", "arc", "raster")
MAX_TOTAL_LENGTH_M = 1.0
MAX_SPEED_M_S = 0.5
MAX_START_M = 0.3
_KEYS = {"straight": [], "arc": ["radius_m"], "raster": ["passes", "pitch_m"]}
_COMMON = ["kind", "length_m", "start_m", "direction_rad", "speed_m_s", "start_s"]
#: a step for the surface's height gradient by central differences (m): error ~ h^2 * third derivative
_GRAD_STEP_M = 1e-6


@dataclass(frozen=True)
class Stroke:
    kind: str
    length_m: float
    speed_m_s: float
    start_m: tuple[float, float] = (0.0, 0.0)
    direction_rad: float = 0.0
    start_s: float = 0.5
    radius_m: float = 0.15
    passes: int = 3
    pitch_m: float = 0.03

    @classmethod
    def from_config(cls, cfg, field_name: str = "stroke") -> Stroke:
        if not isinstance(cfg, dict) or "kind" not in cfg:
            raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(STROKE_KINDS)})")
        kind = choice(f"{field_name}.kind", cfg["kind"], STROKE_KINDS)
        c = check_keys(field_name, cfg, _COMMON + _KEYS[kind], required=["kind", "length_m", "speed_m_s"])
        start = float_list(f"{field_name}.start_m", c.get("start_m", [0.0, 0.0]), length=2)
        for i, v in enumerate(start):
            as_float(f"{field_name}.start_m[{i}]", v, low=-MAX_START_M, high=MAX_START_M)
        out = cls(
            kind=kind,
            length_m=as_float(f"{field_name}.length_m", c["length_m"], low=0.0, low_inclusive=False, high=0.4),
            speed_m_s=as_float(f"{field_name}.speed_m_s", c["speed_m_s"], low=0.0, low_inclusive=False,
                               high=MAX_SPEED_M_S),
            start_m=tuple(start),
            direction_rad=as_float(f"{field_name}.direction_rad", c.get("direction_rad", 0.0), low=-2 * math.pi,
                                   high=2 * math.pi),
            start_s=as_float(f"{field_name}.start_s", c.get("start_s", 0.5), low=0.0),
            radius_m=as_float(f"{field_name}.radius_m", c.get("radius_m", 0.15), low=0.05, high=2.0),
            passes=as_int(f"{field_name}.passes", c.get("passes", 3), low=1, high=8),
            pitch_m=as_float(f"{field_name}.pitch_m", c.get("pitch_m", 0.03), low=0.01, high=0.1),
        )
        if out.total_length_m > MAX_TOTAL_LENGTH_M:
            raise ConfigError(f"{field_name}: total length {out.total_length_m:.6g} m exceeds {MAX_TOTAL_LENGTH_M} m")
        return out

    def to_config(self) -> dict:
        cfg = {"kind": self.kind, "length_m": self.length_m, "start_m": list(self.start_m),
               "direction_rad": self.direction_rad, "speed_m_s": self.speed_m_s, "start_s": self.start_s}
        if self.kind == "arc":
            cfg["radius_m"] = self.radius_m
        if self.kind == "raster":
            cfg["passes"], cfg["pitch_m"] = self.passes, self.pitch_m
        return cfg

    @property
    def total_length_m(self) -> float:
        if self.kind == "raster":
            return self.passes * self.length_m + (self.passes - 1) * math.pi * 0.5 * self.pitch_m
        return self.length_m

    @property
    def end_s(self) -> float:
        """When the minimum-jerk motion ends (its peak speed is 1.875 length / duration)."""
        return self.start_s + 1.875 * self.total_length_m / self.speed_m_s

    def time_law(self) -> Motion:
        """s(t) along the stroke: :class:`fti_env.motion.Motion`'s minimum-jerk profile over the total length."""
        return Motion(length_m=self.total_length_m, start_s=self.start_s, end_s=self.end_s)

    def local_curve(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points (n, 2) and unit tangents (n, 2) of the curve in the local plane at lengths s (n,)."""
        s = np.asarray(s, dtype=float)
        c, d = math.cos(self.direction_rad), math.sin(self.direction_rad)
        e1, e2 = np.array([c, d]), np.array([-d, c])  # along the stroke, and to its left
        if self.kind == "straight":
            return np.asarray(self.start_m) + s[:, None] * e1, np.tile(e1, (len(s), 1))
        if self.kind == "arc":
            r = self.radius_m
            a = s / r
            u, w = r * np.sin(a), r * (1.0 - np.cos(a))
            tu, tw = np.cos(a), np.sin(a)
            return (np.asarray(self.start_m) + u[:, None] * e1 + w[:, None] * e2,
                    tu[:, None] * e1 + tw[:, None] * e2)
        # raster: pass, half circle, pass back, ...
        L, r = self.length_m, 0.5 * self.pitch_m
        turn = math.pi * r
        period = L + turn
        j = np.minimum(np.floor(s / period), self.passes - 1)
        q = s - j * period
        sign = np.where(j % 2 == 0, 1.0, -1.0)  # the direction of pass j along e1
        base_u = np.where(j % 2 == 0, 0.0, L)
        base_w = j * self.pitch_m
        on_pass = q <= L
        u = np.where(on_pass, base_u + sign * q, 0.0)
        w = np.where(on_pass, base_w, 0.0)
        tu = np.where(on_pass, sign, 0.0)
        tw = np.zeros_like(q)
        a = np.clip((q - L) / r, 0.0, math.pi)  # angle along the half circle
        end_u = base_u + sign * L
        u = np.where(on_pass, u, end_u + sign * r * np.sin(a))
        w = np.where(on_pass, w, base_w + r * (1.0 - np.cos(a)))
        tu = np.where(on_pass, tu, sign * np.cos(a))
        tw = np.where(on_pass, tw, np.sin(a))
        return (np.asarray(self.start_m) + u[:, None] * e1 + w[:, None] * e2,
                tu[:, None] * e1 + tw[:, None] * e2)


@dataclass(frozen=True)
class PathTable:
    """The path on the control grid t_k = k T, k = 0 .. n: point (n+1, 3) on the nominal surface, unit
    tangent (n+1, 3), outward unit normal (n+1, 3) of the nominal surface, speed ds/dt (n+1,)."""

    point_m: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray
    speed_m_s: np.ndarray


def lift(surface: Surface, stroke: Stroke, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World points, unit tangents and outward unit normals of the stroke lifted onto ``surface`` at lengths s.
    NaN where the surface has no height under the curve (beyond a cylinder's or sphere's rim)."""
    xy, t2 = stroke.local_curve(s)
    x, y = xy[:, 0], xy[:, 1]
    h = surface.local_height_m(x, y)
    e = _GRAD_STEP_M
    hx = (surface.local_height_m(x + e, y) - surface.local_height_m(x - e, y)) / (2 * e)
    hy = (surface.local_height_m(x, y + e) - surface.local_height_m(x, y - e)) / (2 * e)
    local = np.stack([x, y, h], axis=1)
    local_t = np.stack([t2[:, 0], t2[:, 1], hx * t2[:, 0] + hy * t2[:, 1]], axis=1)
    pose = surface.pose
    point = pose.to_world(local)
    tangent = pose.rotate(local_t)
    normal = surface.query(point).normal
    tangent = tangent - np.sum(tangent * normal, axis=1)[:, None] * normal  # in the tangent plane exactly
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    return point, tangent, normal


def tabulate(surface: Surface, stroke: Stroke, period_s: float, n_steps: int) -> PathTable:
    """The path at every control instant (the minimum-jerk s(t_k) of :func:`fti_env.motion.on_grid`)."""
    s, v = motion_on_grid(stroke.time_law(), period_s, n_steps)
    point, tangent, normal = lift(surface, stroke, np.asarray(s))
    return PathTable(point, tangent, normal, np.asarray(v))
