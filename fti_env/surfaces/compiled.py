"""A compiled second path of :meth:`Surface.query` for the task's use: one query point per row, rows with
different surfaces, all rows in one call.

Each row's surface is a row of a :class:`SurfaceTable` (kind code, pose, radius and side, bump table,
feature table); :func:`query_point` answers one point of one row (numba, scalar loops) and
:func:`query_rows` loops it over rows. It returns what the contact needs: the closest point, the outward
normal and the signed distance (not the curvatures). A row's answer is computed from that row's parameters
and point alone, so it never depends on N or on its neighbours.

It is the same mathematics as the numpy reference (:mod:`fti_env.surfaces`, which stays the reference): the
same formulas, the same safeguarded Newton iteration of the freeform (the same steps, halvings and stopping
tests, per row), the same feature rules. It is not bit for bit: the elementary functions (exp, atan2, sin)
come from another library and may differ in the last bit. **Tolerance**, stated and tested
(``tests/test_surface.py``): closest point and signed distance within 1e-12 m, normal within 1e-12, on a
dense sweep of every kind with random poses, through the worst points: on and within 1e-15 .. 1e-9 radius of
the medial axis (cylinder axis, sphere centre), the freeform at its curvature and slope bounds up to 0.999
of the focal distance (including over its sharpest bump), and each feature's kinks (at the kink where the
feature coordinate is exact, and 1e-9 m to either side). Measured there (about 300,000 points): the analytic
kinds and every featured plane identical; the freeform 2.5e-15 m in the closest point (points beyond its
focal distance), 9.4e-16 in the normal and 8.3e-17 m in the signed distance; features on curved kinds
within 1.4e-17 m and 7.2e-16.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from fti_env.surfaces.analytic import AXIS_TOLERANCE, Cylinder, Plane, Sphere
from fti_env.surfaces.base import Surface
from fti_env.surfaces.features import Burr, Featured, Indent, Step, Texture
from fti_env.surfaces.freeform import (
    CONVERGED_STEP_M,
    HALVINGS,
    MAX_BUMPS,
    NEWTON_STEPS,
    SMALL_STEP_M,
    Freeform,
)

#: kind codes
PLANE, CYLINDER, SPHERE, FREEFORM = 0, 1, 2, 3
#: feature codes: a triangle (burr, indent: signed amplitude), a step, a texture
TRIANGLE, STEP, TEXTURE = 0, 1, 2
#: a feature row: code, three parameters, cos and sin of its direction
FEATURE_WIDTH = 6


class SurfaceTable:
    """The parameters of N rows' surfaces, as arrays (row axis first):

    - ``kind`` (N,) int: PLANE, CYLINDER, SPHERE or FREEFORM;
    - ``pose`` (N, 12): position (3), then the local -> world matrix row by row (9);
    - ``shape`` (N, 2): radius_m and sigma (+1 convex / dome, -1 concave / bowl) of a round kind;
    - ``bumps`` (N, MAX_BUMPS, 4) and ``n_bumps`` (N,): a freeform's (x_m, y_m, height_m, width_m) rows;
    - ``features`` (N, F, FEATURE_WIDTH) and ``n_features`` (N,): code, (amplitude, center, half width) of a
      triangle, (height, position, ramp slope) of a step or (amplitude, wavelength, phase) of a texture,
      then cos and sin of direction_rad. F grows to the most features a row has been given.
    """

    def __init__(self, n: int):
        self.kind = np.zeros(n, np.int64)
        self.pose = np.zeros((n, 12))
        self.pose[:, 3:] = np.eye(3).ravel()
        self.shape = np.zeros((n, 2))
        self.bumps = np.zeros((n, MAX_BUMPS, 4))
        self.n_bumps = np.zeros(n, np.int64)
        self.features = np.zeros((n, 1, FEATURE_WIDTH))
        self.n_features = np.zeros(n, np.int64)

    def set_row(self, i: int, surface: Surface) -> None:
        """Row i takes ``surface`` (any kind, with or without features)."""
        features = surface.features if isinstance(surface, Featured) else ()
        base = surface.base if isinstance(surface, Featured) else surface
        if isinstance(base, Plane):
            self.kind[i] = PLANE
        elif isinstance(base, Cylinder):
            self.kind[i] = CYLINDER
        elif isinstance(base, Sphere):
            self.kind[i] = SPHERE
        elif isinstance(base, Freeform):
            self.kind[i] = FREEFORM
        else:
            raise TypeError(f"no compiled query for the surface kind {type(base).__name__}")
        self.pose[i, :3] = base.pose.position_m
        self.pose[i, 3:] = base.pose.matrix.ravel()
        self.shape[i] = (base.radius_m, base.sigma) if isinstance(base, (Cylinder, Sphere)) else (0.0, 0.0)
        self.bumps[i] = 0.0
        if isinstance(base, Freeform):
            self.bumps[i, :len(base.bumps)] = base.bumps
            self.n_bumps[i] = len(base.bumps)
        else:
            self.n_bumps[i] = 0
        if len(features) > self.features.shape[1]:
            grown = np.zeros((len(self.kind), len(features), FEATURE_WIDTH))
            grown[:, :self.features.shape[1]] = self.features
            self.features = grown
        self.features[i] = 0.0
        for j, f in enumerate(features):
            self.features[i, j] = _feature_row(f)
        self.n_features[i] = len(features)

    def query(self, points_m: np.ndarray, rows: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(closest (n, 3), normal (n, 3), signed distance (n,)) of point j on row ``rows[j]`` (all rows if None)."""
        rows = np.arange(len(self.kind), dtype=np.int64) if rows is None else np.asarray(rows, np.int64)
        pts = np.ascontiguousarray(np.asarray(points_m, float).reshape(len(rows), 3))
        closest, normal, sd = np.zeros((len(rows), 3)), np.zeros((len(rows), 3)), np.zeros(len(rows))
        query_rows(rows, pts, self.kind, self.pose, self.shape, self.bumps, self.n_bumps, self.features,
                   self.n_features, closest, normal, sd)
        return closest, normal, sd


def _feature_row(f) -> list[float]:
    c, s = math.cos(f.direction_rad), math.sin(f.direction_rad)
    if isinstance(f, (Burr, Indent)):
        return [TRIANGLE, f.amplitude_m, f.center_m, f.half_width_m, c, s]
    if isinstance(f, Step):
        return [STEP, f.height_m, f.position_m, f.ramp_slope, c, s]
    if isinstance(f, Texture):
        return [TEXTURE, f.amplitude_m, f.wavelength_m, f.phase_rad, c, s]
    raise TypeError(f"no compiled query for the feature kind {type(f).__name__}")


# ---------------------------------------------------------------------------------------------- the kernels
# The base's local geometry goes into a work vector g of these slots (as LocalGeometry in the reference).
_C, _N, _SD, _K1, _K2, _D1, _U, _V, _GU, _GV = 0, 3, 6, 7, 8, 9, 12, 13, 14, 17
_G_SIZE = 20


@njit(nogil=True, cache=True, error_model="numpy")
def _radial(dx, dy, dz, sigma, radius, e):
    """|(dx, dy, dz)| and its unit vector into e; (0, 0, sigma) within AXIS_TOLERANCE radius of the axis."""
    rho = math.sqrt(dx * dx + dy * dy + dz * dz)
    if rho <= AXIS_TOLERANCE * radius:
        e[0], e[1], e[2] = 0.0, 0.0, sigma
    else:
        e[0], e[1], e[2] = dx / rho, dy / rho, dz / rho
    return rho


@njit(nogil=True, cache=True, error_model="numpy")
def _set3(g, at, x, y, z):
    g[at], g[at + 1], g[at + 2] = x, y, z


@njit(nogil=True, cache=True, error_model="numpy")
def _plane(q, g):
    _set3(g, _C, q[0], q[1], 0.0)
    _set3(g, _N, 0.0, 0.0, 1.0)
    g[_SD], g[_K1], g[_K2] = q[2], 0.0, 0.0
    _set3(g, _D1, 1.0, 0.0, 0.0)
    g[_U], g[_V] = q[0], q[1]
    _set3(g, _GU, 1.0, 0.0, 0.0)
    _set3(g, _GV, 0.0, 1.0, 0.0)


@njit(nogil=True, cache=True, error_model="numpy")
def _cylinder(q, r, s, g, e):
    rho = _radial(q[0], 0.0, q[2] + s * r, s, r, e)
    _set3(g, _C, r * e[0], q[1], r * e[2] - s * r)
    _set3(g, _N, s * e[0], s * e[1], s * e[2])
    g[_SD] = s * (rho - r)
    kappa = s / r
    if s > 0:
        g[_K1], g[_K2] = kappa, 0.0
        _set3(g, _D1, s * e[2], 0.0, -s * e[0])
    else:
        g[_K1], g[_K2] = 0.0, kappa
        _set3(g, _D1, 0.0, 1.0, 0.0)
    g[_U], g[_V] = r * math.atan2(e[0], s * e[2]), q[1]
    _set3(g, _GU, s * e[2], 0.0, -s * e[0])
    _set3(g, _GV, 0.0, 1.0, 0.0)


@njit(nogil=True, cache=True, error_model="numpy")
def _sphere(q, r, s, g, e):
    rho = _radial(q[0], q[1], q[2] + s * r, s, r, e)
    _set3(g, _C, r * e[0], r * e[1], r * e[2] - s * r)
    _set3(g, _N, s * e[0], s * e[1], s * e[2])
    g[_SD] = s * (rho - r)
    g[_K1], g[_K2] = s / r, s / r
    cos_lat = math.sqrt(e[0] * e[0] + e[2] * e[2])
    if cos_lat < 1e-12:  # a pole: local x and z as the tangents
        c = 1.0
        _set3(g, _D1, 1.0, 0.0, 0.0)
        _set3(g, _GV, 0.0, 0.0, 1.0)
    else:
        c = cos_lat
        _set3(g, _D1, s * e[2] / c, 0.0, -s * e[0] / c)
        _set3(g, _GV, -e[1] * e[0] / c, cos_lat, -e[1] * e[2] / c)
    _set3(g, _GU, g[_D1] / c, g[_D1 + 1] / c, g[_D1 + 2] / c)
    g[_U] = r * math.atan2(e[0], s * e[2])
    g[_V] = r * math.asin(min(max(e[1], -1.0), 1.0))


@njit(nogil=True, cache=True, error_model="numpy")
def _jet(bumps, nb, x, y, j):
    """h, hx, hy, hxx, hxy, hyy at (x, y) into j (6,), summed bump after bump."""
    for m in range(6):
        j[m] = 0.0
    for k in range(nb):
        cx, cy, a, w = bumps[k, 0], bumps[k, 1], bumps[k, 2], bumps[k, 3]
        dx, dy, w2 = x - cx, y - cy, w * w
        gk = a * math.exp(-(dx * dx + dy * dy) / (2.0 * w2))
        j[0] += gk
        j[1] += -gk * dx / w2
        j[2] += -gk * dy / w2
        j[3] += gk * (dx * dx / w2 - 1.0) / w2
        j[4] += gk * dx * dy / (w2 * w2)
        j[5] += gk * (dy * dy / w2 - 1.0) / w2


@njit(nogil=True, cache=True, error_model="numpy")
def _height(bumps, nb, x, y):
    h = 0.0
    for k in range(nb):
        cx, cy, a, w = bumps[k, 0], bumps[k, 1], bumps[k, 2], bumps[k, 3]
        h += a * math.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2.0 * w * w))
    return h


@njit(nogil=True, cache=True, error_model="numpy")
def _freeform(q, bumps, nb, g, j):
    """The reference's safeguarded Newton (:meth:`Freeform.foot`) for one row, then its geometry."""
    x, y = q[0], q[1]
    for _ in range(NEWTON_STEPS):
        _jet(bumps, nb, x, y, j)
        r = j[0] - q[2]
        gx = (x - q[0]) + r * j[1]
        gy = (y - q[1]) + r * j[2]
        gn_a, gn_b, gn_c = 1.0 + j[1] * j[1], j[1] * j[2], 1.0 + j[2] * j[2]  # Gauss-Newton, always PD
        a, b, c = gn_a + r * j[3], gn_b + r * j[4], gn_c + r * j[5]  # the full Hessian
        det = a * c - b * b
        if not (a > 0.0 and det > 1e-12 * (a * a + c * c)):
            a, b, c = gn_a, gn_b, gn_c
        det = a * c - b * b
        sx, sy = -(c * gx - b * gy) / det, -(a * gy - b * gx) / det
        phi = (x - q[0]) ** 2 + (y - q[1]) ** 2 + r * r
        step2 = sx * sx + sy * sy
        small = step2 <= SMALL_STEP_M * SMALL_STEP_M
        alpha = 1.0
        for _ in range(HALVINGS):
            tx, ty = x + alpha * sx, y + alpha * sy
            dz = _height(bumps, nb, tx, ty) - q[2]
            if small or (tx - q[0]) ** 2 + (ty - q[1]) ** 2 + dz * dz <= phi:
                x, y = tx, ty
                break
            alpha *= 0.5
        if not step2 > CONVERGED_STEP_M * CONVERGED_STEP_M:
            break
    _jet(bumps, nb, x, y, j)
    hx, hy = j[1], j[2]
    w = math.sqrt(1.0 + hx * hx + hy * hy)
    n0, n1, n2 = -hx / w, -hy / w, 1.0 / w
    _set3(g, _C, x, y, j[0])
    _set3(g, _N, n0, n1, n2)
    g[_SD] = (q[0] - x) * n0 + (q[1] - y) * n1 + (q[2] - j[0]) * n2
    _principal(j, w, g)
    g[_U], g[_V] = x, y
    _set3(g, _GU, 1.0 - n0 * n0, -n0 * n1, -n0 * n2)
    _set3(g, _GV, -n1 * n0, 1.0 - n1 * n1, -n1 * n2)


@njit(nogil=True, cache=True, error_model="numpy")
def _principal(j, w, g):
    """k1 >= k2 and the unit direction of k1 of the graph (:func:`fti_env.surfaces.freeform._principal`)."""
    hx, hy = j[1], j[2]
    e, f, gg = 1.0 + hx * hx, hx * hy, 1.0 + hy * hy
    l, m, nn = -j[3] / w, -j[4] / w, -j[5] / w
    w2 = w * w
    a00, a01 = (gg * l - f * m) / w2, (gg * m - f * nn) / w2
    a10, a11 = (e * m - f * l) / w2, (e * nn - f * m) / w2
    half_trace = 0.5 * (a00 + a11)
    det = a00 * a11 - a01 * a10
    root = math.sqrt(max(half_trace * half_trace - det, 0.0))
    k1, k2 = half_trace + root, half_trace - root
    p_x, p_y = a01, k1 - a00
    q_x, q_y = k1 - a11, a10
    if p_x * p_x + p_y * p_y >= q_x * q_x + q_y * q_y:
        cx, cy = p_x, p_y
    else:
        cx, cy = q_x, q_y
    if cx * cx + cy * cy <= 1e-24 * (1.0 + k1 * k1):
        cx, cy = 1.0, 0.0
    t0, t1, t2 = cx, cy, cx * hx + cy * hy
    length = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
    g[_K1], g[_K2] = k1, k2
    _set3(g, _D1, t0 / length, t1 / length, t2 / length)


@njit(nogil=True, cache=True, error_model="numpy")
def _profile(f, s):
    """delta(s), delta'(s) of one feature row (right-sided slopes at kinks; :mod:`fti_env.surfaces.features`)."""
    code = f[0]
    if code == TRIANGLE:
        amp, center, hw = f[1], f[2], f[3]
        d = s - center
        delta = amp * max(0.0, 1.0 - abs(d) / hw)
        slope = 0.0
        if abs(d) < hw:
            slope = -amp / hw * (1.0 if d >= 0.0 else -1.0)
        return delta, slope
    if code == STEP:
        height, position, ramp = f[1], f[2], f[3]
        if height == 0.0:
            return 0.0, 0.0
        u = (s - position) / (height / ramp)
        slope = ramp if (u >= 0.0 and u < 1.0) else 0.0
        return height * min(max(u, 0.0), 1.0), slope
    amp, k = f[1], 2.0 * math.pi / f[2]
    arg = k * s + f[3]
    return amp * math.sin(arg), amp * k * math.cos(arg)


@njit(nogil=True, cache=True, error_model="numpy")
def _featured(q, feats, nf, g, out_c, out_n):
    """The featured normal and signed distance (:meth:`Featured.local_geometry`); returns sd, writes the
    local closest point and normal."""
    n0, n1, n2 = g[_N], g[_N + 1], g[_N + 2]
    a0, a1, a2 = g[_D1], g[_D1 + 1], g[_D1 + 2]
    b0, b1, b2 = n1 * a2 - n2 * a1, n2 * a0 - n0 * a2, n0 * a1 - n1 * a0  # d2 = n x d1
    delta = 0.0
    for m in range(nf):
        c, sn = feats[m, 4], feats[m, 5]
        delta += _profile(feats[m], c * g[_U] + sn * g[_V])[0]
    f1, f2 = 1.0 / (1.0 + delta * g[_K1]), 1.0 / (1.0 + delta * g[_K2])
    t1, t2 = 0.0, 0.0
    for m in range(nf):
        c, sn = feats[m, 4], feats[m, 5]
        slope = _profile(feats[m], c * g[_U] + sn * g[_V])[1]
        s0 = c * g[_GU] + sn * g[_GV]
        s1 = c * g[_GU + 1] + sn * g[_GV + 1]
        s2 = c * g[_GU + 2] + sn * g[_GV + 2]
        t1 += slope * ((s0 * a0 + s1 * a1 + s2 * a2) * f1)
        t2 += slope * ((s0 * b0 + s1 * b1 + s2 * b2) * f2)
    norm = math.sqrt(1.0 + t1 * t1 + t2 * t2)
    out_n[0] = (n0 - t1 * a0 - t2 * b0) / norm
    out_n[1] = (n1 - t1 * a1 - t2 * b1) / norm
    out_n[2] = (n2 - t1 * a2 - t2 * b2) / norm
    sd = (g[_SD] - delta) / norm
    for a in range(3):
        out_c[a] = q[a] - sd * out_n[a]
    return sd


@njit(nogil=True, cache=True, error_model="numpy")
def query_point(point, kind, pose, shape, bumps, nb, feats, nf, closest, normal, work):
    """One world point (3,) on one row's surface: writes ``closest`` (3,) and ``normal`` (3,), returns the
    signed distance. ``work`` is scratch of at least 32 floats."""
    q, g, e, j = work[0:3], work[3:3 + _G_SIZE], work[23:26], work[26:32]
    d0, d1, d2 = point[0] - pose[0], point[1] - pose[1], point[2] - pose[2]
    for a in range(3):  # R^T (x - p), R stored row by row
        q[a] = pose[3 + a] * d0 + pose[6 + a] * d1 + pose[9 + a] * d2
    if kind == PLANE:
        _plane(q, g)
    elif kind == CYLINDER:
        _cylinder(q, shape[0], shape[1], g, e)
    elif kind == SPHERE:
        _sphere(q, shape[0], shape[1], g, e)
    else:
        _freeform(q, bumps, nb, g, j)
    lc, ln = e, j[0:3]  # scratch reused: the local answers
    if nf > 0:
        sd = _featured(q, feats, nf, g, lc, ln)
    else:
        sd = g[_SD]
        for a in range(3):
            lc[a], ln[a] = g[_C + a], g[_N + a]
    for a in range(3):  # p + R c, R n
        m0, m1, m2 = pose[3 + 3 * a], pose[4 + 3 * a], pose[5 + 3 * a]
        closest[a] = m0 * lc[0] + m1 * lc[1] + m2 * lc[2] + pose[a]
        normal[a] = m0 * ln[0] + m1 * ln[1] + m2 * ln[2]
    return sd


@njit(nogil=True, cache=True, error_model="numpy")
def query_rows(rows, points, kind, pose, shape, bumps, n_bumps, features, n_features, closest, normal, sd):
    """Point j on row ``rows[j]``'s surface, for every j: closest (n, 3), normal (n, 3), sd (n,)."""
    work = np.empty(32)
    for j in range(rows.shape[0]):
        i = rows[j]
        sd[j] = query_point(points[j], kind[i], pose[i], shape[i], bumps[i], n_bumps[i], features[i], n_features[i],
                            closest[j], normal[j], work)
