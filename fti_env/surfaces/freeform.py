"""The freeform kind: a smooth random height field, a sum of Gaussian bumps over the local plane.

``z = h(x, y) = sum_k height_k exp(-((x - x_k)^2 + (y - y_k)^2) / (2 width_k^2))`` in the local frame,
free space on +z. The closest point minimises ``|(x, y, h(x, y)) - q|^2`` by safeguarded Newton steps
from the vertical projection (x, y) = (q_x, q_y): a Newton step where the Hessian is positive
definite, else a Gauss-Newton step, each halved until the distance decreases (a step under 1 um is
taken whole: near the minimum rounding hides the decrease). A row stops by its own test (a step under
1e-13 m) or after NEWTON_STEPS, so its answer never depends on the batch. The normal and the
curvatures come from h's analytic first and second derivatives at that point. The tolerance, stated
and measured: :mod:`fti_env.surfaces`.

Bounds: |curvature| <= sum_k |height_k| / width_k^2 (the largest eigenvalue of a Gaussian's Hessian is
|height| / width^2, at its centre), held under MAX_CURVATURE_1_PER_M and under 1 / the tool radius;
|slope| <= e^(-1/2) sum_k |height_k| / width_k, held under MAX_SLOPE.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from fti_env.surfaces.base import LocalGeometry, Surface, const_vec, dot, vec
from fti_env.surfaces.pose import Pose
from fti_env.validation import ConfigError, as_float, as_int, check_keys

MAX_BUMPS = 64
MAX_HEIGHT_M = 0.1
MIN_WIDTH_M = 0.01
MAX_WIDTH_M = 2.0
MAX_CENTER_M = 2.0
#: the curvature bound of the sum (1/m): radius of curvature at least 5 cm
MAX_CURVATURE_1_PER_M = 20.0
#: the slope bound of the sum (dimensionless, |grad h|)
MAX_SLOPE = 1.0
#: most Newton iterations, and step halvings per iteration
NEWTON_STEPS = 12
HALVINGS = 6
#: a Newton step shorter than this is taken without the decrease test; one shorter than
#: CONVERGED_STEP_M is the row's last (see ``foot``)
SMALL_STEP_M = 1e-6
CONVERGED_STEP_M = 1e-13

_BUMP_KEYS = ("x_m", "y_m", "height_m", "width_m")


@dataclass(frozen=True)
class _Jet:
    """h and its first and second derivatives at N points."""

    h: np.ndarray
    hx: np.ndarray
    hy: np.ndarray
    hxx: np.ndarray
    hxy: np.ndarray
    hyy: np.ndarray


@dataclass(frozen=True, eq=False)
class Freeform(Surface):
    """A sum of Gaussian bumps; ``bumps`` (K, 4) rows of (x_m, y_m, height_m, width_m) in the local frame."""

    kind: ClassVar[str] = "freeform"
    PARAMS: ClassVar[tuple[str, ...]] = ("bumps",)
    pose: Pose = dataclasses.field(default_factory=Pose.make)
    bumps: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 4)))

    # ------------------------------------------------------------------ the height field
    def height(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """h(x, y) for x, y of any (broadcast) shape."""
        x, y = np.asarray(x, float)[..., None], np.asarray(y, float)[..., None]
        cx, cy, a, w = self.bumps.T
        return _sum_last(a * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2.0 * w * w)), np.broadcast(x, y).shape[:-1])

    def jet(self, x: np.ndarray, y: np.ndarray) -> _Jet:
        """h, its gradient and its Hessian at (x, y), (N,) each."""
        cx, cy, a, w = self.bumps.T
        dx, dy, w2 = x[:, None] - cx, y[:, None] - cy, w * w  # (N, K)
        g = a * np.exp(-(dx * dx + dy * dy) / (2.0 * w2))
        terms = np.stack([g, -g * dx / w2, -g * dy / w2, g * (dx * dx / w2 - 1.0) / w2, g * dx * dy / (w2 * w2),
                          g * (dy * dy / w2 - 1.0) / w2])  # (6, N, K)
        return _Jet(*_sum_last(terms, terms.shape[:-1]))

    def _objective(self, x, y, q):
        dz = self.height(x, y) - q[:, 2]
        return (x - q[:, 0]) ** 2 + (y - q[:, 1]) ** 2 + dz * dz

    def foot(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The local (x, y) of the closest point to each q (N, 3).

        A row stops (frozen, never touched again) once its step is under CONVERGED_STEP_M, or after
        NEWTON_STEPS; the loops end early only when no row is left to change, so a row's answer is
        its own iterates' whatever the batch."""
        x, y = q[:, 0].copy(), q[:, 1].copy()
        active = np.ones(len(q), dtype=bool)
        for _ in range(NEWTON_STEPS):
            j = self.jet(x, y)
            r = j.h - q[:, 2]
            gx = (x - q[:, 0]) + r * j.hx
            gy = (y - q[:, 1]) + r * j.hy
            gn_a, gn_b, gn_c = 1.0 + j.hx * j.hx, j.hx * j.hy, 1.0 + j.hy * j.hy  # Gauss-Newton, always PD
            a, b, c = gn_a + r * j.hxx, gn_b + r * j.hxy, gn_c + r * j.hyy  # the full Hessian
            det = a * c - b * b
            newton = (a > 0.0) & (det > 1e-12 * (a * a + c * c))
            a, b, c = np.where(newton, a, gn_a), np.where(newton, b, gn_b), np.where(newton, c, gn_c)
            det = a * c - b * b
            sx, sy = -(c * gx - b * gy) / det, -(a * gy - b * gx) / det
            phi = (x - q[:, 0]) ** 2 + (y - q[:, 1]) ** 2 + r * r
            # near the minimum phi's rounding (mostly h's) hides the gain of a move, so a strict decrease
            # test would stop Newton short: a step under SMALL_STEP_M (far below any bump's width) is
            # taken whole, a descent direction that cannot carry the point anywhere else
            step2 = sx * sx + sy * sy
            small = step2 <= SMALL_STEP_M * SMALL_STEP_M
            pending = active.copy()
            alpha = 1.0
            for _ in range(HALVINGS):
                tx, ty = x + alpha * sx, y + alpha * sy
                take = pending & (small | (self._objective(tx, ty, q) <= phi))
                x, y = np.where(take, tx, x), np.where(take, ty, y)
                pending &= ~take
                if not pending.any():
                    break
                alpha *= 0.5
            active &= step2 > CONVERGED_STEP_M * CONVERGED_STEP_M
            if not active.any():
                break
        return x, y

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        n = len(q)
        x, y = self.foot(q)
        j = self.jet(x, y)
        w = np.sqrt(1.0 + j.hx * j.hx + j.hy * j.hy)
        normal = vec(-j.hx / w, -j.hy / w, 1.0 / w)
        closest = vec(x, y, j.h)
        sd = dot(q - closest, normal)
        k1, k2, d1 = _principal(j, w)
        ex, ey = const_vec(n, 1.0, 0.0, 0.0), const_vec(n, 0.0, 1.0, 0.0)
        grad_u = ex - normal[:, 0:1] * normal  # the surface gradient of u = x: e_x projected on the tangent plane
        grad_v = ey - normal[:, 1:2] * normal
        return LocalGeometry(closest, normal, sd, k1, k2, d1, x, y, grad_u, grad_v)

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return self.height(np.asarray(x, float), np.asarray(y, float))

    # ------------------------------------------------------------------ bounds, error, config
    def curvature_bound_1_per_m(self) -> float:
        """sum_k |height_k| / width_k^2: bounds |k1|, |k2| everywhere."""
        return float(sum(abs(a) / (w * w) for _, _, a, w in self.bumps.tolist()))

    def max_abs_curvature_1_per_m(self) -> float:
        return self.curvature_bound_1_per_m()

    def slope_bound(self) -> float:
        """e^(-1/2) sum_k |height_k| / width_k: bounds |grad h| everywhere."""
        return float(math.exp(-0.5) * sum(abs(a) / w for _, _, a, w in self.bumps.tolist()))

    def scaled(self, curvature_scale: float) -> "Freeform":
        """Heights times ``curvature_scale`` (the amplitude error)."""
        b = self.bumps.copy()
        b[:, 2] *= curvature_scale
        return dataclasses.replace(self, bumps=_frozen(b))

    def with_pose(self, pose: Pose) -> "Freeform":
        return dataclasses.replace(self, pose=pose)

    def check(self, field_name: str, tool_radius_m: float) -> None:
        """The bounds across bumps: curvature and slope."""
        k = self.curvature_bound_1_per_m()
        limit = min(MAX_CURVATURE_1_PER_M, 1.0 / tool_radius_m)
        if k > limit:
            raise ConfigError(f"{field_name}: the freeform curvature bound sum |height_m| / width_m^2 is {k:g} 1/m, "
                              f"above the bound {limit:g} 1/m (min of {MAX_CURVATURE_1_PER_M:g} and 1 / tool radius)")
        s = self.slope_bound()
        if s > MAX_SLOPE:
            raise ConfigError(f"{field_name}: the freeform slope bound e^-0.5 sum |height_m| / width_m is {s:g}, "
                              f"above the bound {MAX_SLOPE:g}")

    @classmethod
    def from_params(cls, raw: dict, pose: Pose, field_name: str, tool_radius_m: float) -> "Freeform":
        """``bumps: [{x_m, y_m, height_m, width_m}, ...]`` (1 to MAX_BUMPS of them)."""
        bumps = raw.get("bumps")
        name = f"{field_name}.bumps"
        if not isinstance(bumps, (list, tuple)) or not 1 <= len(bumps) <= MAX_BUMPS:
            raise ConfigError(f"{name}: expected a list of 1 to {MAX_BUMPS} bumps, got {bumps!r}")
        rows = []
        for i, bump in enumerate(bumps):
            b = check_keys(f"{name}[{i}]", bump, _BUMP_KEYS, required=_BUMP_KEYS)
            rows.append((as_float(f"{name}[{i}].x_m", b["x_m"], low=-MAX_CENTER_M, high=MAX_CENTER_M),
                         as_float(f"{name}[{i}].y_m", b["y_m"], low=-MAX_CENTER_M, high=MAX_CENTER_M),
                         as_float(f"{name}[{i}].height_m", b["height_m"], low=-MAX_HEIGHT_M, high=MAX_HEIGHT_M),
                         as_float(f"{name}[{i}].width_m", b["width_m"], low=MIN_WIDTH_M, high=MAX_WIDTH_M)))
        surface = cls(pose=pose, bumps=_frozen(np.array(rows, dtype=float)))
        surface.check(field_name, tool_radius_m)
        return surface

    def to_config(self) -> dict:
        return {"kind": self.kind, "pose": self.pose.to_config(),
                "bumps": [dict(zip(_BUMP_KEYS, row)) for row in self.bumps.tolist()]}

    @staticmethod
    def draw_config(rng: np.random.Generator, n_bumps: int, extent_m: float, height_m: tuple[float, float],
                    width_m: tuple[float, float], field_name: str = "freeform") -> dict:
        """A freeform config (without pose) of ``n_bumps`` bumps: centres uniform in the square
        [-extent_m, extent_m]^2, heights and widths uniform in their [low, high] ranges. The ranges are
        refused where their worst case could break the curvature or slope bound, so every draw is valid."""
        as_int(f"{field_name}.n_bumps", n_bumps, low=1, high=MAX_BUMPS)
        as_float(f"{field_name}.extent_m", extent_m, low=0.0, high=MAX_CENTER_M)
        h_lo, h_hi = (as_float(f"{field_name}.height_m[{i}]", v, low=-MAX_HEIGHT_M, high=MAX_HEIGHT_M)
                      for i, v in enumerate(height_m))
        w_lo, w_hi = (as_float(f"{field_name}.width_m[{i}]", v, low=MIN_WIDTH_M, high=MAX_WIDTH_M)
                      for i, v in enumerate(width_m))
        if h_hi < h_lo or w_hi < w_lo:
            raise ConfigError(f"{field_name}: ranges must be [low, high] with low <= high, got "
                              f"height_m {list(height_m)}, width_m {list(width_m)}")
        worst = n_bumps * max(abs(h_lo), abs(h_hi)) / (w_lo * w_lo)
        if worst > MAX_CURVATURE_1_PER_M:
            raise ConfigError(f"{field_name}: n_bumps * max|height_m| / min(width_m)^2 = {worst:g} 1/m could exceed "
                              f"the curvature bound {MAX_CURVATURE_1_PER_M:g} 1/m")
        worst_slope = math.exp(-0.5) * n_bumps * max(abs(h_lo), abs(h_hi)) / w_lo
        if worst_slope > MAX_SLOPE:
            raise ConfigError(f"{field_name}: e^-0.5 n_bumps * max|height_m| / min(width_m) = {worst_slope:g} could "
                              f"exceed the slope bound {MAX_SLOPE:g}")
        bumps = []
        for _ in range(n_bumps):
            x, y = rng.uniform(-extent_m, extent_m, size=2)
            bumps.append({"x_m": float(x), "y_m": float(y), "height_m": float(rng.uniform(h_lo, h_hi)),
                          "width_m": float(rng.uniform(w_lo, w_hi))})
        return {"kind": "freeform", "bumps": bumps}


def _sum_last(t: np.ndarray, shape: tuple) -> np.ndarray:
    """The sum over the last axis (the bumps), added one bump after another: a fixed order whatever
    the other dimensions (numpy's own reduction may pair terms differently for different shapes)."""
    out = np.zeros(shape)
    for k in range(t.shape[-1]):
        out = out + t[..., k]
    return out


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float).reshape(-1, 4)
    a.setflags(write=False)
    return a


def _principal(j: _Jet, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Principal curvatures k1 >= k2 (convex positive: a bump's top is > 0) and the unit direction of k1,
    from the shape operator A = I^-1 II of the graph (first form I, second form II = -Hess h / w)."""
    e, f, g = 1.0 + j.hx * j.hx, j.hx * j.hy, 1.0 + j.hy * j.hy
    l, m, nn = -j.hxx / w, -j.hxy / w, -j.hyy / w
    w2 = w * w  # det I
    a00, a01 = (g * l - f * m) / w2, (g * m - f * nn) / w2
    a10, a11 = (e * m - f * l) / w2, (e * nn - f * m) / w2
    half_trace = 0.5 * (a00 + a11)
    det = a00 * a11 - a01 * a10
    root = np.sqrt(np.maximum(half_trace * half_trace - det, 0.0))
    k1, k2 = half_trace + root, half_trace - root
    # an eigenvector of A for k1 in the coordinates (dx, dy): the larger of its two textbook forms
    p_x, p_y = a01, k1 - a00
    q_x, q_y = k1 - a11, a10
    use_p = p_x * p_x + p_y * p_y >= q_x * q_x + q_y * q_y
    cx, cy = np.where(use_p, p_x, q_x), np.where(use_p, p_y, q_y)
    umbilic = cx * cx + cy * cy <= 1e-24 * (1.0 + k1 * k1)
    cx, cy = np.where(umbilic, 1.0, cx), np.where(umbilic, 0.0, cy)
    t = vec(cx, cy, cx * j.hx + cy * j.hy)  # dx (1, 0, hx) + dy (0, 1, hy)
    t = t / np.sqrt(dot(t, t))[:, None]
    return k1, k2, t
