"""Surfaces (fti_env.surfaces) against computations they do not share: closest points by dense sampling
and scipy minimisation of each kind's own parametrisation, normals and curvatures by finite differences
of implicit functions written here, signs on known points, pose invariance, property tests (hypothesis),
bit-identical rows whatever the batch, the freeform's stated tolerance on a dense sweep, features, the
true surface, config errors and the MuJoCo drawing (ray casts on the compiled geoms)."""

import math

import mujoco
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize, root
from scipy.spatial.transform import Rotation

from fti_env.surfaces import (ErrorRanges, Featured, Freeform, SurfaceError, draw_true_surface, mjcf,
                              render_geoms, surface_from_config, true_surface)
from fti_env.validation import ConfigError

PROPS = settings(max_examples=120, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

ANALYTIC = [
    {"kind": "plane"},
    {"kind": "cylinder", "radius_m": 0.15, "side": "convex"},
    {"kind": "cylinder", "radius_m": 0.12, "side": "concave"},
    {"kind": "sphere", "radius_m": 0.18, "side": "dome"},
    {"kind": "sphere", "radius_m": 0.1, "side": "bowl"},
]
FREEFORM = {"kind": "freeform", "bumps": [
    {"x_m": 0.02, "y_m": -0.01, "height_m": 0.012, "width_m": 0.04},
    {"x_m": -0.06, "y_m": 0.05, "height_m": -0.008, "width_m": 0.05},
    {"x_m": 0.08, "y_m": 0.07, "height_m": 0.02, "width_m": 0.09}]}
FEATURED = [
    {"kind": "plane", "features": [{"kind": "burr", "center_m": 0.02, "half_width_m": 0.05},
                                   {"kind": "texture", "amplitude_m": 0.0005, "wavelength_m": 0.04, "direction_rad": 0.7}]},
    {"kind": "cylinder", "radius_m": 0.15, "features": [{"kind": "step", "position_m": -0.01, "ramp_slope": 0.3}]},
    {"kind": "sphere", "radius_m": 0.2, "side": "bowl",
     "features": [{"kind": "indent", "depth_m": 0.004, "center_m": 0.0, "half_width_m": 0.04, "direction_rad": -0.4}]},
    {**FREEFORM, "features": [{"kind": "texture", "amplitude_m": 0.0003, "wavelength_m": 0.03}]},
]


# ---------------------------------------------------------------------------------------------- helpers
def with_pose(cfg, rotvec, position):
    return {**cfg, "pose": {"position_m": list(map(float, position)), "rotvec_rad": list(map(float, rotvec))}}


def random_pose(rng):
    return Rotation.random(random_state=rng).as_rotvec(), rng.uniform(-0.5, 0.5, 3)


def sigma(cfg):
    return 1.0 if cfg.get("side", "convex") in ("convex", "dome") else -1.0


class Frame:
    """The pose as the test sees it: scipy's Rotation.apply, not the module's products."""

    def __init__(self, rotvec, position):
        self.r, self.p = Rotation.from_rotvec(rotvec), np.asarray(position, float)
        self.ex, self.ey, self.ez = (self.r.apply(e) for e in np.eye(3))

    def world(self, local):
        return self.r.apply(local) + self.p

    def local(self, x):
        return self.r.inv().apply(np.asarray(x) - self.p)


def implicit(cfg, frame):
    """The outward-positive implicit function F(x) of an analytic kind (a signed distance) or a
    freeform (local z - h), written from the geometry alone; x is (..., 3)."""
    kind, s = cfg["kind"], sigma(cfg)
    if kind == "plane":
        return lambda x: (np.asarray(x) - frame.p) @ frame.ez
    if kind == "freeform":
        bumps = [(b["x_m"], b["y_m"], b["height_m"], b["width_m"]) for b in cfg["bumps"]]

        def f(x):
            q = frame.local(np.asarray(x).reshape(-1, 3))
            return (q[:, 2] - height(bumps, q[:, 0], q[:, 1])).reshape(np.shape(x)[:-1])
        return f
    r = cfg["radius_m"]
    c = frame.p - s * r * frame.ez
    if kind == "cylinder":
        def f(x):
            d = np.asarray(x) - c
            along = d @ frame.ey
            return s * (np.linalg.norm(d - along[..., None] * frame.ey, axis=-1) - r)
        return f
    return lambda x: s * (np.linalg.norm(np.asarray(x) - c, axis=-1) - r)


def height(bumps, x, y):
    return sum(a * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * w * w)) for cx, cy, a, w in bumps)


def parametrisation(cfg, frame):
    """X(a, b) on an analytic surface (world), with a dense grid of (a, b) to start a search from."""
    kind, s = cfg["kind"], sigma(cfg)
    if kind == "plane":
        return (lambda a, b: frame.p + a * frame.ex + b * frame.ey), np.meshgrid(*[np.linspace(-1, 1, 41)] * 2)
    r = cfg["radius_m"]
    c = frame.p - s * r * frame.ez
    if kind == "cylinder":
        def x(theta, t):
            return c + t * frame.ey + r * (np.cos(theta) * frame.ez + np.sin(theta) * frame.ex)
        return x, np.meshgrid(np.linspace(-math.pi, math.pi, 181), np.linspace(-1, 1, 81))

    def x(theta, phi):
        return c + r * (np.sin(theta) * np.cos(phi) * frame.ex + np.sin(theta) * np.sin(phi) * frame.ey
                        + np.cos(theta) * frame.ez)
    return x, np.meshgrid(np.linspace(0, math.pi, 91), np.linspace(-math.pi, math.pi, 181))


def fd_gradient(f, x, h=1e-6):
    return np.stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(3)], axis=-1)


def fd_hessian(f, x, h=1e-4):
    e = np.eye(3)
    out = np.zeros(x.shape[:-1] + (3, 3))
    for i in range(3):
        for j in range(3):
            out[..., i, j] = (f(x + h * e[i] + h * e[j]) - f(x + h * e[i] - h * e[j])
                              - f(x - h * e[i] + h * e[j]) + f(x - h * e[i] - h * e[j])) / (4 * h * h)
    return out


def curvatures_from_implicit(f, x):
    """Principal curvatures (descending) at surface points x (N, 3) from F's gradient and Hessian: the
    eigenvalues of the tangent-projected Hessian over |grad F| (outward-positive F: a dome's are +1/R)."""
    g = fd_gradient(f, x)
    hess = fd_hessian(f, x)
    out = []
    for gi, hi in zip(g, hess):
        n = gi / np.linalg.norm(gi)
        t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        t = np.stack([t1, t2])
        out.append(np.sort(np.linalg.eigvalsh(t @ hi @ t.T / np.linalg.norm(gi)))[::-1])
    return np.array(out)


def queries(rng, frame, n, spread=0.12):
    return frame.world(rng.uniform(-spread, spread, (n, 3)))


# ---------------------------------------------------------------------------------------------- analytic kinds
@pytest.mark.parametrize("cfg", ANALYTIC, ids=lambda c: f"{c['kind']}-{c.get('side', '')}")
def test_analytic_closest_point_against_dense_sampling_and_minimize(cfg):
    rng = np.random.default_rng(1)
    rotvec, position = random_pose(rng)
    frame = Frame(rotvec, position)
    surface = surface_from_config(with_pose(cfg, rotvec, position))
    x_of, (ga, gb) = parametrisation(cfg, frame)
    f = implicit(cfg, frame)
    pts = queries(rng, frame, 30)
    res = surface.query(pts)
    samples = x_of(ga[..., None], gb[..., None])  # (rows, cols, 3)
    for i, q in enumerate(pts):
        d2 = np.sum((samples - q) ** 2, axis=-1)
        k = np.unravel_index(np.argmin(d2), d2.shape)
        best = minimize(lambda ab: np.sum((x_of(ab[0], ab[1]) - q) ** 2), [ga[k], gb[k]], method="Nelder-Mead",
                        options={"xatol": 1e-11, "fatol": 1e-24, "maxiter": 400})
        closest = x_of(*best.x)
        assert np.linalg.norm(res.closest_m[i] - closest) < 1e-7
        distance = np.linalg.norm(q - closest)
        assert res.signed_distance_m[i] == pytest.approx(math.copysign(distance, f(q)), abs=1e-9)


@pytest.mark.parametrize("cfg", [*ANALYTIC, FREEFORM], ids=lambda c: f"{c['kind']}-{c.get('side', '')}")
def test_normal_and_curvatures_by_finite_differences(cfg):
    rng = np.random.default_rng(2)
    rotvec, position = random_pose(rng)
    frame = Frame(rotvec, position)
    surface = surface_from_config(with_pose(cfg, rotvec, position))
    f = implicit(cfg, frame)
    res = surface.query(queries(rng, frame, 40, spread=0.08))
    g = fd_gradient(f, res.closest_m)
    assert np.max(np.abs(f(res.closest_m))) < 1e-12  # on the surface
    np.testing.assert_allclose(res.normal, g / np.linalg.norm(g, axis=1)[:, None], atol=1e-7)
    np.testing.assert_allclose(res.curvature_1_per_m, curvatures_from_implicit(f, res.closest_m), atol=2e-4)
    # direction_1 is a unit tangent along which the normal curvature is k1
    d1 = res.direction_1
    np.testing.assert_allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-12)
    assert np.max(np.abs(np.sum(d1 * res.normal, axis=1))) < 1e-12
    hess = fd_hessian(f, res.closest_m)
    normal_curvature = np.einsum("ni,nij,nj->n", d1, hess, d1) / np.linalg.norm(g, axis=1)
    np.testing.assert_allclose(normal_curvature, res.curvature_1_per_m[:, 0], atol=2e-4)


def test_signed_distance_on_known_points():
    rng = np.random.default_rng(3)
    rotvec, p = random_pose(rng)
    n = Rotation.from_rotvec(rotvec).apply([0.0, 0.0, 1.0])
    R = 0.2

    def sd(cfg, pts):
        return surface_from_config(with_pose(cfg, rotvec, p)).signed_distance_m(np.array(pts))

    d = np.array([0.05, -0.03, 0.11])
    np.testing.assert_allclose(sd({"kind": "plane"}, p + d[:, None] * n), d, atol=1e-15)
    # dome and convex cylinder: free space above the origin, the centre / axis inside at depth R
    for kind in ("sphere", "cylinder"):
        np.testing.assert_allclose(sd({"kind": kind, "radius_m": R}, [p + 0.05 * n, p - 0.05 * n, p - R * n]),
                                   [0.05, -0.05, -R], atol=1e-15)
    # bowl and concave tube: the centre / axis is free space, R from the wall; behind the wall is inside
    for kind, side in (("sphere", "bowl"), ("cylinder", "concave")):
        np.testing.assert_allclose(sd({"kind": kind, "radius_m": R, "side": side}, [p + 0.05 * n, p - 0.05 * n, p + R * n]),
                                   [0.05, -0.05, R], atol=1e-15)
    # on the medial axis the normal is the pose's +z
    res = surface_from_config(with_pose({"kind": "sphere", "radius_m": R}, rotvec, p)).query(p - R * n)
    np.testing.assert_allclose(res.normal[0], n, atol=1e-15)


@pytest.mark.parametrize("cfg", [*ANALYTIC, FREEFORM, *FEATURED], ids=lambda c: f"{c['kind']}-{len(c.get('features', []))}")
def test_pose_invariance(cfg):
    """Turning and moving the surface and the queries together turns the answers and keeps distances and curvatures."""
    rng = np.random.default_rng(4)
    rotvec, position = random_pose(rng)
    turn, shift = Rotation.random(random_state=rng), rng.uniform(-0.3, 0.3, 3)
    moved_rot = turn * Rotation.from_rotvec(rotvec)
    a = surface_from_config(with_pose(cfg, rotvec, position))
    b = surface_from_config(with_pose(cfg, moved_rot.as_rotvec(), turn.apply(position) + shift))
    pts = queries(rng, Frame(rotvec, position), 200, spread=0.1)
    ra, rb = a.query(pts), b.query(turn.apply(pts) + shift)
    np.testing.assert_allclose(rb.closest_m, turn.apply(ra.closest_m) + shift, atol=1e-11)
    np.testing.assert_allclose(rb.normal, turn.apply(ra.normal), atol=1e-9)
    np.testing.assert_allclose(rb.signed_distance_m, ra.signed_distance_m, atol=1e-11)
    np.testing.assert_allclose(rb.curvature_1_per_m, ra.curvature_1_per_m, atol=1e-6)


_KIND = st.sampled_from(ANALYTIC + [FREEFORM])
_ROTVEC = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)
_POINT = st.lists(st.floats(-0.3, 0.3), min_size=3, max_size=3)


@PROPS
@given(cfg=_KIND, rotvec=_ROTVEC, position=_POINT, local_q=_POINT)
def test_properties_of_one_query(cfg, rotvec, position, local_q):
    frame = Frame(rotvec, position)
    surface = surface_from_config(with_pose(cfg, rotvec, position))
    q = frame.world(np.array(local_q))
    res = surface.query(q)
    c, n, sd = res.closest_m[0], res.normal[0], res.signed_distance_m[0]
    f = implicit(cfg, frame)
    assert abs(f(c)) < 1e-12  # the closest point lies on the surface
    assert abs(np.linalg.norm(n) - 1.0) < 1e-14
    assert abs(np.linalg.norm(q - c) - abs(sd)) < 1e-12
    np.testing.assert_allclose(c + sd * n, q, atol=1e-12)
    if abs(sd) > 1e-9:
        assert math.copysign(1.0, sd) == math.copysign(1.0, f(q))
    # away from the medial axis, the normal is parallel to q - closest
    if cfg["kind"] in ("cylinder", "sphere"):
        r = cfg["radius_m"]
        local = frame.local(q) - np.array([0.0, 0.0, -sigma(cfg) * r])
        off_axis = np.hypot(local[0], local[2]) if cfg["kind"] == "cylinder" else np.linalg.norm(local)
        if off_axis < 1e-6:
            return
    if abs(sd) > 1e-9:
        assert np.linalg.norm(np.cross(n, (q - c) / np.linalg.norm(q - c))) < 1e-9


@pytest.mark.parametrize("cfg", [*ANALYTIC, FREEFORM, *FEATURED], ids=lambda c: f"{c['kind']}-{len(c.get('features', []))}")
def test_rows_never_depend_on_the_batch(cfg):
    rng = np.random.default_rng(5)
    rotvec, position = random_pose(rng)
    surface = surface_from_config(with_pose(cfg, rotvec, position))
    pts = queries(rng, Frame(rotvec, position), 1001, spread=0.2)
    whole = surface.query(pts)
    backwards = surface.query(pts[::-1].copy())
    for i in (0, 1, 7, 500, 1000):
        alone = surface.query(pts[i])
        for field, a, b, c in zip(whole._fields, whole, alone, backwards):
            assert np.array_equal(a[i], b[0]), field
            assert np.array_equal(a[i], c[len(pts) - 1 - i]), field
    pair = surface.query(pts[[3, 900]])
    assert all(np.array_equal(a[[3, 900]], b) for a, b in zip(whole, pair))


# ---------------------------------------------------------------------------------------------- freeform tolerance
def _freeform_at_bounds(rng, n_bumps):
    """Random bumps scaled until the curvature bound (19.98 1/m of 20) or the slope bound binds."""
    b = np.column_stack([rng.uniform(-0.12, 0.12, n_bumps), rng.uniform(-0.12, 0.12, n_bumps),
                         rng.uniform(-0.01, 0.01, n_bumps), rng.uniform(0.02, 0.1, n_bumps)])
    k = np.sum(np.abs(b[:, 2]) / b[:, 3] ** 2)
    slope = math.exp(-0.5) * np.sum(np.abs(b[:, 2]) / b[:, 3])
    b[:, 2] *= min(19.98 / k, 0.999 / slope)
    return {"kind": "freeform", "bumps": [dict(zip(("x_m", "y_m", "height_m", "width_m"), row)) for row in b.tolist()]}


def _reference_foot(bumps, q, start):
    """The closest point by scipy (BFGS on the squared distance, then the stationarity equations solved
    by MINPACK's hybrid method): independent of the module's Newton."""
    def objective(z):
        h, hx, hy = 0.0, 0.0, 0.0
        for cx, cy, a, w in bumps:
            g = a * math.exp(-((z[0] - cx) ** 2 + (z[1] - cy) ** 2) / (2 * w * w))
            h, hx, hy = h + g, hx - g * (z[0] - cx) / w ** 2, hy - g * (z[1] - cy) / w ** 2
        d = np.array([z[0] - q[0], z[1] - q[1], h - q[2]])
        return d @ d, np.array([2 * d[0] + 2 * d[2] * hx, 2 * d[1] + 2 * d[2] * hy]), (h, hx, hy)

    z = minimize(lambda z: objective(z)[:2], start, jac=True, method="BFGS", options={"gtol": 1e-13}).x
    z = root(lambda z: objective(z)[1], z, method="hybr", options={"xtol": 1e-15}).x
    h, hx, hy = objective(z)[2]
    n = np.array([-hx, -hy, 1.0]) / math.sqrt(1 + hx * hx + hy * hy)
    return np.array([z[0], z[1], h]), n


def test_freeform_tolerance_on_a_dense_sweep():
    """The stated tolerance: within the focal distance 1 / (curvature bound) of the surface the closest
    point, the normal and the signed distance agree with an independent minimisation to 1e-12, and the
    answer is the global closest point (never farther than the best of a dense grid around the query).
    Beyond it (to 3x the focal distance) the answer is a stationary point: on the surface, normal
    parallel to the query minus the closest point."""
    rng = np.random.default_rng(6)
    worst = {"closest": 0.0, "normal": 0.0, "sd": 0.0}
    for trial in range(3):
        cfg = _freeform_at_bounds(rng, 6)
        s = surface_from_config(cfg)  # the module's own bounds accept it
        bumps = s.bumps.tolist()
        focal = 1.0 / s.curvature_bound_1_per_m()
        n = 2000
        xy = rng.uniform(-0.2, 0.2, (n, 2))
        up = rng.uniform(-0.999, 0.999, n) * focal
        # the worst points: over and under the sharpest bump's centre at the focal distance
        sharpest = max(bumps, key=lambda b: abs(b[2]) / b[3] ** 2)
        xy = np.vstack([xy, [sharpest[:2]] * 2])
        up = np.concatenate([up, [0.999 * focal, -0.999 * focal]])
        q = np.column_stack([xy, height(bumps, xy[:, 0], xy[:, 1]) + up])  # local frame == world (no pose)
        res = s.query(q)
        # global: no point of a dense grid around the query (which holds the closest point) is nearer
        grid = np.linspace(-1.2 * focal, 1.2 * focal, 41)
        gx, gy = q[:, 0, None, None] + grid[None, :, None], q[:, 1, None, None] + grid[None, None, :]
        d2 = (gx - q[:, 0, None, None]) ** 2 + (gy - q[:, 1, None, None]) ** 2 + (height(bumps, gx, gy) - q[:, 2, None, None]) ** 2
        grid_best = np.sqrt(d2.reshape(len(q), -1).min(axis=1))
        assert np.all(np.abs(res.signed_distance_m) <= grid_best + 1e-12)
        # precise: an independent minimisation at the worst stationarity residuals, the two worst points
        # and a random sample
        residual = np.linalg.norm(np.cross(q - res.closest_m, res.normal), axis=1)
        check = np.unique(np.concatenate([np.argsort(residual)[-20:], [n, n + 1], rng.choice(n, 40, replace=False)]))
        for i in check:
            start = grid_best_xy = np.unravel_index(np.argmin(d2[i]), d2[i].shape)
            start = [gx[i, grid_best_xy[0], 0], gy[i, 0, grid_best_xy[1]]]
            closest, normal = _reference_foot(bumps, q[i], start)
            sd = math.copysign(np.linalg.norm(q[i] - closest), (q[i] - closest) @ normal)
            worst["closest"] = max(worst["closest"], np.linalg.norm(res.closest_m[i] - closest))
            worst["normal"] = max(worst["normal"], np.linalg.norm(res.normal[i] - normal))
            worst["sd"] = max(worst["sd"], abs(res.signed_distance_m[i] - sd))
        # beyond the focal distance: a stationary point
        far = np.column_stack([xy[:500], height(bumps, xy[:500, 0], xy[:500, 1]) + rng.uniform(-3, 3, 500) * focal])
        rf = s.query(far)
        assert np.max(np.abs(rf.closest_m[:, 2] - height(bumps, rf.closest_m[:, 0], rf.closest_m[:, 1]))) < 1e-15
        assert np.max(np.linalg.norm(np.cross(far - rf.closest_m, rf.normal), axis=1)) < 1e-12
    assert max(worst.values()) < 1e-12, worst


def test_freeform_draw_is_within_its_bounds_and_reproducible():
    a = Freeform.draw_config(np.random.default_rng(8), 8, 0.15, (-0.004, 0.004), (0.04, 0.08))
    b = Freeform.draw_config(np.random.default_rng(8), 8, 0.15, (-0.004, 0.004), (0.04, 0.08))
    assert a == b and len(a["bumps"]) == 8
    s = surface_from_config(a)
    assert s.curvature_bound_1_per_m() <= 20.0
    res = s.query(np.random.default_rng(9).uniform(-0.2, 0.2, (2000, 3)) * [1, 1, 0.1])
    assert np.all(np.abs(res.curvature_1_per_m) <= s.curvature_bound_1_per_m())
    with pytest.raises(ConfigError, match=r"freeform: n_bumps \* max\|height_m\| / min\(width_m\)\^2 = 800 1/m"):
        Freeform.draw_config(np.random.default_rng(8), 8, 0.15, (-0.01, 0.01), (0.01, 0.08))


# ---------------------------------------------------------------------------------------------- features
def test_burr_on_a_plane_is_exact_on_its_flanks():
    """A burr on a turned plane: where the perpendicular's foot lies inside one flank, the distance,
    foot and normal are those of that flank's plane (computed here as a point-line distance in 2-D)."""
    rng = np.random.default_rng(10)
    rotvec, position = random_pose(rng)
    frame = Frame(rotvec, position)
    h, c, w = 0.005, 0.02, 0.05
    s = surface_from_config(with_pose({"kind": "plane", "features": [
        {"kind": "burr", "height_m": h, "center_m": c, "half_width_m": w}]}, rotvec, position))
    n_checked = 0
    for side in (-1.0, 1.0):  # the rising flank from (c - w, 0) to (c, h), the falling one to (c + w, 0)
        a, b = np.array([c + side * w, 0.0]), np.array([c, h])
        t = (b - a) / np.linalg.norm(b - a)
        normal2 = np.array([side * t[1], -side * t[0]]) if side > 0 else np.array([-t[1], t[0]])
        local = np.column_stack([rng.uniform(c - w, c + w, 400), rng.uniform(-0.1, 0.1, 400), rng.uniform(-0.004, 0.01, 400)])
        rel = local[:, [0, 2]] - a
        along = rel @ t
        foot2 = a + along[:, None] * t
        inside = (along > 1e-4) & (along < np.linalg.norm(b - a) - 1e-4)
        res = s.query(frame.world(local))
        expect_foot = frame.world(np.column_stack([foot2[:, 0], local[:, 1], foot2[:, 1]]))
        expect_sd = rel @ normal2
        expect_n = frame.r.apply(np.array([normal2[0], 0.0, normal2[1]]))
        # the point is over this flank (where the other flank or the plain is not nearer)
        over = inside & (np.sign(local[:, 0] - c) == side)
        over &= np.abs(expect_sd) < 0.3 * np.minimum(along, np.linalg.norm(b - a) - along)
        np.testing.assert_allclose(res.closest_m[over], expect_foot[over], atol=1e-15)
        np.testing.assert_allclose(res.signed_distance_m[over], expect_sd[over], atol=1e-15)
        np.testing.assert_allclose(res.normal[over], np.broadcast_to(expect_n, res.normal[over].shape), atol=1e-15)
        n_checked += over.sum()
    assert n_checked > 200


@pytest.mark.parametrize("feature, vertices, bound_per_m", [
    ({"kind": "burr", "height_m": 0.005, "center_m": 0.0, "half_width_m": 0.1},
     [[-1, 0], [-0.1, 0], [0, 0.005], [0.1, 0], [1, 0]], 1.3e-3),  # the paper's burr
    ({"kind": "step", "height_m": 0.003, "position_m": 0.0, "ramp_slope": 0.5},
     [[-1, 0], [0, 0], [0.006, 0.003], [1, 0.003]], 0.11),
], ids=["paper-burr", "steep-step"])
def test_feature_distance_error_near_kinks_is_as_stated(feature, vertices, bound_per_m):
    """The first-order distance of a featured plane against the exact distance to the profile's polyline,
    at heights d of 1 mm and 10 mm over it: |error| <= bound * d (the features module's stated numbers)."""
    s = surface_from_config({"kind": "plane", "features": [feature]})
    v = np.array(vertices, dtype=float)
    x = np.linspace(-0.15, 0.15, 6001)
    for d in (0.001, 0.01):
        p = np.column_stack([x, np.interp(x, v[:, 0], v[:, 1]) + d])
        exact = np.full(len(p), np.inf)
        for a, b in zip(v[:-1], v[1:]):
            t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
            exact = np.minimum(exact, np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1))
        sd = s.signed_distance_m(np.column_stack([x, 0 * x, p[:, 1]]))
        assert np.max(np.abs(sd - exact)) <= bound_per_m * d
        assert np.max(np.abs(sd - exact)) >= 0.5 * bound_per_m * d  # the bound is the measured size, not slack


def test_texture_on_a_plane_curvature_is_the_curve_s():
    a, lam, phase = 0.001, 0.05, 0.3
    s = surface_from_config({"kind": "plane", "features": [
        {"kind": "texture", "amplitude_m": a, "wavelength_m": lam, "phase_rad": phase}]})
    x = np.linspace(-0.1, 0.1, 401)
    k = 2 * math.pi / lam
    z = a * np.sin(k * x + phase)
    res = s.query(np.column_stack([x, np.zeros_like(x), z]))
    dz, ddz = a * k * np.cos(k * x + phase), -a * k * k * np.sin(k * x + phase)
    np.testing.assert_allclose(res.signed_distance_m, 0.0, atol=1e-17)
    np.testing.assert_allclose(res.normal, np.column_stack([-dz, 0 * x, np.ones_like(x)]) / np.sqrt(1 + dz * dz)[:, None], atol=1e-15)
    along = -ddz / (1 + dz * dz) ** 1.5  # a crest (ddz < 0) is convex
    np.testing.assert_allclose(np.sort(res.curvature_1_per_m, axis=1),
                               np.sort(np.column_stack([along, 0 * x]), axis=1), atol=1e-12)


def _featured_implicit(cfg, frame):
    """F(q) = sd_base(q) - sum delta(s(q)) with the base's coordinates written here from the geometry."""
    base = implicit({k: v for k, v in cfg.items() if k != "features"}, frame)
    s_sign, kind = sigma(cfg), cfg["kind"]

    def coords(q):
        loc = frame.local(np.asarray(q).reshape(-1, 3))
        if kind == "plane":
            return loc[:, 0], loc[:, 1]
        r = cfg["radius_m"]
        d = loc - [0.0, 0.0, -s_sign * r]
        if kind == "cylinder":
            return r * np.arctan2(d[:, 0], s_sign * d[:, 2]), loc[:, 1]
        dn = d / np.linalg.norm(d, axis=1)[:, None]
        return r * np.arctan2(dn[:, 0], s_sign * dn[:, 2]), r * np.arcsin(dn[:, 1])

    def delta(f, s):
        if f["kind"] == "step":
            h = f.get("height_m", 0.003)
            return h * np.clip((s - f["position_m"]) * f["ramp_slope"] / h, 0, 1)
        if f["kind"] == "texture":
            return f["amplitude_m"] * np.sin(2 * math.pi * s / f["wavelength_m"] + f.get("phase_rad", 0.0))
        size = f.get("height_m", 0.005) if f["kind"] == "burr" else -f.get("depth_m", 0.01)
        return size * np.maximum(0.0, 1 - np.abs(s - f["center_m"]) / f["half_width_m"])

    def total(q):
        u, v = coords(q)
        out = 0.0
        for f in cfg["features"]:
            phi = f.get("direction_rad", 0.0)
            out = out + delta(f, math.cos(phi) * u + math.sin(phi) * v)
        return out

    return (lambda q: base(q) - total(q).reshape(np.shape(q)[:-1])), total


@pytest.mark.parametrize("cfg", FEATURED[1:3], ids=["step-on-cylinder", "indent-on-bowl"])
def test_features_on_curved_kinds_normal_by_finite_differences(cfg):
    """On points of the featured surface (the base point moved by delta along its normal), the signed
    distance is 0 and the normal is grad F / |grad F| of the implicit function written here."""
    rng = np.random.default_rng(11)
    rotvec, position = random_pose(rng)
    frame = Frame(rotvec, position)
    s = surface_from_config(with_pose(cfg, rotvec, position))
    base = surface_from_config(with_pose({k: v for k, v in cfg.items() if k != "features"}, rotvec, position))
    f, total = _featured_implicit(cfg, frame)
    on_base = base.query(queries(rng, frame, 300, spread=0.06)).closest_m
    pts = on_base + total(on_base)[:, None] * base.query(on_base).normal
    res = s.query(pts)
    g = fd_gradient(f, pts, h=1e-7)
    smooth = np.linalg.norm(fd_gradient(f, pts, h=1e-5) - g, axis=1) < 1e-6  # away from the kinks
    assert smooth.sum() > 200
    np.testing.assert_allclose(res.signed_distance_m, 0.0, atol=1e-15)
    np.testing.assert_allclose(res.normal[smooth], (g / np.linalg.norm(g, axis=1)[:, None])[smooth], atol=1e-7)
    # the slope shows: the featured normal differs from the base's where the feature is sloped
    tilt = np.linalg.norm(res.normal - base.query(pts).normal, axis=1)
    assert tilt.max() > 0.05


def test_features_validation():
    with pytest.raises(ConfigError, match=r"surface.features\[0\].height_m: must be <= 0.05, got 0.06"):
        surface_from_config({"kind": "plane", "features": [{"kind": "burr", "height_m": 0.06}]})
    with pytest.raises(ConfigError, match=r"steepest slopes sum to 0.6, above the bound 0.5"):
        surface_from_config({"kind": "plane", "features": [{"kind": "step", "ramp_slope": 0.4},
                                                           {"kind": "burr", "height_m": 0.01, "half_width_m": 0.05}]})
    with pytest.raises(ConfigError, match=r"surface.features\[0\]: the texture's curvature .* above 1 / tool radius"):
        surface_from_config({"kind": "plane", "features": [{"kind": "texture", "amplitude_m": 0.0005, "wavelength_m": 0.01}]})
    with pytest.raises(ConfigError, match=r"surface.features\[0\].kind: 'groove' is not one of"):
        surface_from_config({"kind": "plane", "features": [{"kind": "groove"}]})
    # a feature taller than the base's radius allows (0.02 m burr on a 0.03 m tube: 0.667 > 0.5)
    with pytest.raises(ConfigError, match=r"surface.features: the features' largest offsets sum to 0.02 m; times the "
                                          r"base's largest curvature 33.3333 1/m that is 0.666667, above the bound 0.5"):
        surface_from_config({"kind": "cylinder", "radius_m": 0.03, "side": "concave",
                             "features": [{"kind": "burr", "height_m": 0.02, "half_width_m": 0.1}]})
    # and the curvature error may not bend the base past it
    tube = surface_from_config({"kind": "cylinder", "radius_m": 0.03, "side": "concave",
                                "features": [{"kind": "burr", "height_m": 0.014, "half_width_m": 0.1}]})
    with pytest.raises(ConfigError, match=r"surface_error.curvature_scale \(\[0.8, 1\]\): .* above the bound 0.5"):
        draw_true_surface(tube, ErrorRanges.from_config({"curvature_scale": [0.8, 1.0]}), np.random.default_rng(0))


# ---------------------------------------------------------------------------------------------- nominal vs true
@pytest.mark.parametrize("cfg", [ANALYTIC[0], ANALYTIC[2], ANALYTIC[3], FREEFORM], ids=["plane", "tube", "dome", "freeform"])
def test_true_surface_offset_tilt_and_curvature(cfg):
    rng = np.random.default_rng(12)
    rotvec, position = random_pose(rng)
    frame = Frame(rotvec, position)
    nominal = surface_from_config(with_pose(cfg, rotvec, position))
    axis = frame.r.apply([math.cos(0.4), math.sin(0.4), 0.0])
    pivot = frame.world([0.03, -0.02, 0.0])
    tilt = Rotation.from_rotvec(math.radians(8) * axis)
    # rigid errors: each nominal point X goes to pivot + tilt (X - pivot) + offset n0, its normal turns with it
    true = true_surface(nominal, SurfaceError(0.012, math.radians(8), axis, pivot, 1.0))
    nominal_pts = nominal.query(queries(rng, frame, 200, spread=0.06))
    moved = pivot + tilt.apply(nominal_pts.closest_m - pivot) + 0.012 * frame.ez
    res = true.query(moved)
    np.testing.assert_allclose(res.signed_distance_m, 0.0, atol=1e-12)
    np.testing.assert_allclose(res.normal, tilt.apply(nominal_pts.normal), atol=1e-9)
    # the tilt is the angle between the nominal and the true normal at the origin (the axis is tangent there)
    if cfg["kind"] != "freeform":
        n_true = true.query(pivot + tilt.apply(frame.p - pivot) + 0.012 * frame.ez).normal[0]
        assert math.degrees(math.acos(n_true @ frame.ez)) == pytest.approx(8.0, abs=1e-6)
    # curvature error: the radius times the scale, the surface still through the origin with normal +z
    bent = true_surface(nominal, SurfaceError(0.0, 0.0, axis, pivot, 1.1))
    if cfg["kind"] in ("cylinder", "sphere"):
        at_origin = bent.query(frame.p + 0.001 * frame.ez)
        assert at_origin.signed_distance_m[0] == pytest.approx(0.001, abs=1e-13)
        np.testing.assert_allclose(at_origin.normal[0], frame.ez, atol=1e-13)
        k = at_origin.curvature_1_per_m[0]
        assert k[np.argmax(np.abs(k))] == pytest.approx(sigma(cfg) / (cfg["radius_m"] * 1.1), rel=1e-9)
    if cfg["kind"] == "freeform":
        np.testing.assert_array_equal(bent.bumps[:, 2], 1.1 * nominal.bumps[:, 2])


def test_true_surface_carries_the_features():
    """A featured surface's true surface is the true base with the same features (the same bits)."""
    rng = np.random.default_rng(16)
    rotvec, position = random_pose(rng)
    cfg = with_pose(FEATURED[1], rotvec, position)
    err = SurfaceError(-0.01, 0.1, Rotation.from_rotvec(rotvec).apply([0.0, 1.0, 0.0]), np.array(position), 0.9)
    true = true_surface(surface_from_config(cfg), err)
    base_true = true_surface(surface_from_config({k: v for k, v in cfg.items() if k != "features"}), err)
    rebuilt = Featured(base_true, surface_from_config(cfg).features)
    pts = queries(rng, Frame(rotvec, position), 100)
    assert all(np.array_equal(a, b) for a, b in zip(true.query(pts), rebuilt.query(pts)))
    # and as config (the pose through a rotation vector: equal to rounding)
    again = surface_from_config(true.to_config())
    np.testing.assert_allclose(again.query(pts).closest_m, true.query(pts).closest_m, atol=1e-14)
    assert true.base.radius_m == pytest.approx(0.9 * 0.15)


def test_true_surface_draws():
    ranges = ErrorRanges.from_config({"offset_m": [-0.015, 0.015], "tilt_rad": [0.0, math.radians(10)],
                                      "curvature_scale": [0.9, 1.1]})
    nominal = surface_from_config({"kind": "cylinder", "radius_m": 0.2, "side": "concave"})
    draws = [draw_true_surface(nominal, ranges, np.random.default_rng(i), pivot_m=[0.0, 0.1, 0.0])[1] for i in range(200)]
    offsets = np.array([d.offset_m for d in draws])
    tilts = np.array([d.tilt_rad for d in draws])
    scales = np.array([d.curvature_scale for d in draws])
    assert offsets.min() >= -0.015 and offsets.max() <= 0.015 and np.ptp(offsets) > 0.02
    assert tilts.min() >= 0.0 and tilts.max() <= math.radians(10)
    assert scales.min() >= 0.9 and scales.max() <= 1.1
    for d in draws[:20]:  # the tilt axis is a unit tangent of the nominal surface at its origin
        assert abs(np.linalg.norm(d.tilt_axis) - 1.0) < 1e-12 and abs(d.tilt_axis[2]) < 1e-12
    # the same seed, the same draw; the stream does not depend on the kind (a plane draws all four numbers)
    again = draw_true_surface(nominal, ranges, np.random.default_rng(3), pivot_m=[0.0, 0.1, 0.0])[1]
    assert again.to_info() == draws[3].to_info()
    ref = np.random.default_rng(3)  # the documented order: offset, tilt, azimuth, curvature scale
    offset, tilt, azimuth, scale = (ref.uniform(-0.015, 0.015), ref.uniform(0.0, math.radians(10)),
                                    ref.uniform(0.0, 2 * math.pi), ref.uniform(0.9, 1.1))
    assert (again.offset_m, again.tilt_rad, again.curvature_scale) == (offset, tilt, scale)
    np.testing.assert_allclose(again.tilt_axis, [math.cos(azimuth), math.sin(azimuth), 0.0], atol=1e-15)
    plane = draw_true_surface(surface_from_config({"kind": "plane"}), ranges, np.random.default_rng(3))[1]
    assert plane.offset_m == draws[3].offset_m and plane.tilt_rad == draws[3].tilt_rad and plane.curvature_scale == 1.0


def test_true_surface_ranges_validation():
    with pytest.raises(ConfigError, match=r"surface_error.offset_m\[1\]: must be <= 0.03, got 0.05"):
        ErrorRanges.from_config({"offset_m": [0.0, 0.05]})
    with pytest.raises(ConfigError, match=r"surface_error.tilt_rad: expected \[low, high\] with low <= high"):
        ErrorRanges.from_config({"tilt_rad": [0.1, 0.0]})
    with pytest.raises(ConfigError, match=r"surface_error: unknown key\(s\) \['bend'\]"):
        ErrorRanges.from_config({"bend": 1.0})
    tight = surface_from_config({"kind": "sphere", "radius_m": 0.011, "side": "bowl"})
    with pytest.raises(ConfigError, match=r"curvature_scale: the low scale 0.8 makes the concave radius 0.0088 m"):
        draw_true_surface(tight, ErrorRanges.from_config({"curvature_scale": [0.8, 1.0]}), np.random.default_rng(0))
    sharp = surface_from_config({"kind": "freeform", "bumps": [{"x_m": 0, "y_m": 0, "height_m": 0.019, "width_m": 0.031}]})
    with pytest.raises(ConfigError, match=r"freeform curvature bound .* above the bound 20 1/m"):
        draw_true_surface(sharp, ErrorRanges.from_config({"curvature_scale": [1.0, 1.2]}), np.random.default_rng(0))


# ---------------------------------------------------------------------------------------------- config
@pytest.mark.parametrize("cfg, message", [
    ({"kind": "cone"}, r"surface.kind: 'cone' is not one of \['plane', 'cylinder', 'sphere', 'freeform'\]"),
    ({"kind": "plane", "radius_m": 1.0}, r"surface: unknown key\(s\) \['radius_m'\]"),
    ({"kind": "cylinder"}, r"surface: missing required key\(s\) \['radius_m'\]"),
    ({"kind": "cylinder", "radius_m": 0.008, "side": "concave"},
     r"surface.radius_m: a concave surface's radius must exceed the tool radius 0.01 m, got 0.008"),
    ({"kind": "sphere", "radius_m": 0.01, "side": "bowl"}, r"must exceed the tool radius 0.01 m, got 0.01"),
    ({"kind": "sphere", "radius_m": 0.2, "side": "convex"}, r"surface.side: 'convex' is not one of \['dome', 'bowl'\]"),
    ({"kind": "sphere", "radius_m": 200}, r"surface.radius_m: must be <= 100, got 200"),
    ({"kind": "plane", "pose": {"position_m": [0, 0, 11]}}, r"surface.pose.position_m\[2\]: must be <= 10, got 11"),
    ({"kind": "plane", "pose": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0.1, 1]]}}, r"surface.pose.matrix: not orthonormal"),
    ({"kind": "plane", "pose": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}}, r"surface.pose.matrix: a reflection"),
    ({"kind": "plane", "pose": {"rotvec_rad": [0, 0]}}, r"surface.pose.rotvec_rad: expected 3 numbers, got 2"),
    ({"kind": "freeform", "bumps": []}, r"surface.bumps: expected a list of 1 to 64 bumps"),
    ({"kind": "freeform", "bumps": [{"x_m": 0, "y_m": 0, "height_m": 0.01}]},
     r"surface.bumps\[0\]: missing required key\(s\) \['width_m'\]"),
    ({"kind": "freeform", "bumps": [{"x_m": 0, "y_m": 0, "height_m": 0.01, "width_m": 0.005}]},
     r"surface.bumps\[0\].width_m: must be >= 0.01, got 0.005"),
    ({"kind": "freeform", "bumps": [{"x_m": 0, "y_m": 0, "height_m": 0.03, "width_m": 0.03}]},
     r"surface: the freeform curvature bound sum \|height_m\| / width_m\^2 is 33.3333 1/m, above the bound 20 1/m"),
])
def test_config_errors_name_the_field_value_and_bound(cfg, message):
    with pytest.raises(ConfigError, match=message):
        surface_from_config(cfg)


def test_tool_radius_is_a_parameter():
    tube = {"kind": "cylinder", "radius_m": 0.02, "side": "concave"}
    surface_from_config(tube)
    with pytest.raises(ConfigError, match=r"must exceed the tool radius 0.025 m, got 0.02"):
        surface_from_config(tube, tool_radius_m=0.025)


@pytest.mark.parametrize("cfg", [*ANALYTIC, FREEFORM, *FEATURED], ids=lambda c: f"{c['kind']}-{len(c.get('features', []))}")
def test_config_round_trip_through_yaml(cfg):
    rng = np.random.default_rng(13)
    rotvec, position = random_pose(rng)
    s = surface_from_config(with_pose(cfg, rotvec, position))
    again = surface_from_config(yaml.safe_load(yaml.safe_dump(s.to_config())))
    pts = rng.uniform(-0.5, 0.5, (50, 3))
    assert all(np.array_equal(a, b) for a, b in zip(s.query(pts), again.query(pts)))
    assert isinstance(again, Featured) == bool(cfg.get("features"))


def test_pose_accepts_a_matrix_like_the_rotation_vector():
    rotvec = [0.3, -1.1, 0.4]
    m = Rotation.from_rotvec(rotvec).as_matrix().tolist()
    a = surface_from_config({"kind": "sphere", "radius_m": 0.1, "pose": {"position_m": [0.4, 0, 0.5], "rotvec_rad": rotvec}})
    b = surface_from_config({"kind": "sphere", "radius_m": 0.1, "pose": {"position_m": [0.4, 0, 0.5], "matrix": m}})
    pts = np.random.default_rng(14).uniform(0.2, 0.6, (20, 3))
    np.testing.assert_allclose(a.query(pts).closest_m, b.query(pts).closest_m, atol=1e-15)


# ---------------------------------------------------------------------------------------------- drawing
@pytest.mark.parametrize("cfg, atol", [(ANALYTIC[0], 1e-9), (ANALYTIC[1], 1e-9), (ANALYTIC[3], 1e-9),
                                       (ANALYTIC[2], 2e-4), (ANALYTIC[4], 2e-4), (FREEFORM, 2e-4), (FEATURED[0], 5e-4)],
                         ids=["box", "cylinder", "sphere", "tube-hfield", "bowl-hfield", "freeform-hfield", "featured-hfield"])
def test_render_geoms_compile_and_ray_casts_hit_the_surface(cfg, atol):
    """The geoms compile in MuJoCo, and a ray cast down the local -z axis hits them where the surface is."""
    rotvec, position = [0.3, 0.5, -0.2], [0.4, 0.0, 0.5]
    frame = Frame(rotvec, position)
    s = surface_from_config(with_pose(cfg, rotvec, position))
    assets, bodies = mjcf(render_geoms(s, half_extent_m=0.08, resolution=129))
    model = mujoco.MjModel.from_xml_string(f"<mujoco><asset>{assets}</asset><worldbody>{bodies}</worldbody></mujoco>")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geom = np.zeros(1, dtype=np.int32)
    rng = np.random.default_rng(15)
    for x, y in rng.uniform(-0.05, 0.05, (25, 2)):
        start = frame.world(np.array([x, y, 0.3]))
        distance = mujoco.mj_ray(model, data, start, -frame.ez, None, 1, -1, geom)
        hit = start - distance * frame.ez
        assert geom[0] >= 0
        assert abs(s.signed_distance_m(hit)[0]) < atol


# ---------------------------------------------------------------------------------------------- the compiled path
#: the stated agreement of fti_env.surfaces.compiled with the numpy reference (closest point and signed
#: distance in m, normal unit-free)
COMPILED_TOLERANCE = 1e-12
FEATURE_KINKS = [  # a featured plane (identity pose: the feature coordinate s is the query's x exactly) and its kinks
    ({"kind": "burr", "height_m": 0.005, "center_m": 0.02, "half_width_m": 0.05}, [-0.03, 0.02, 0.07]),
    ({"kind": "indent", "depth_m": 0.01, "center_m": -0.01, "half_width_m": 0.04}, [-0.05, -0.01, 0.03]),
    ({"kind": "step", "height_m": 0.003, "position_m": 0.01, "ramp_slope": 0.5}, [0.01, 0.016]),
    ({"kind": "texture", "amplitude_m": 0.0005, "wavelength_m": 0.03, "phase_rad": 0.4}, [0.0]),
]


def _compiled(surface, points):
    from fti_env.surfaces.compiled import SurfaceTable

    table = SurfaceTable(1)
    table.set_row(0, surface)
    return table.query(points, np.zeros(len(points), np.int64))


def _worst_points(cfg, rng):
    """Local points through each kind's hard places: the medial axis (on it, and 1e-15 .. 1e-9 radius off
    it, across the on-axis threshold), the freeform's sharpest bump at 0.999 of its focal distance above and
    below, and the features' kinks (on them and 1e-9 m to either side, at several heights)."""
    pts = [rng.uniform(-0.2, 0.2, (2000, 3))]
    s, r = sigma(cfg), cfg.get("radius_m", 0.0)
    offsets = np.array([0.0, 1e-15, 1e-13, 0.999e-12, 1e-12, 1.001e-12, 1e-11, 1e-9])
    if cfg["kind"] in ("cylinder", "sphere"):
        d = rng.normal(size=(len(offsets) * 20, 3))
        if cfg["kind"] == "cylinder":
            d[:, 1] = 0.0
        d /= np.linalg.norm(d, axis=1)[:, None]
        p = np.repeat(offsets, 20)[:, None] * r * d + [0.0, 0.0, -s * r]
        if cfg["kind"] == "cylinder":
            p[:, 1] = rng.uniform(-0.2, 0.2, len(p))
        pts.append(p)
    if cfg["kind"] == "freeform":
        bumps = [(b["x_m"], b["y_m"], b["height_m"], b["width_m"]) for b in cfg["bumps"]]
        focal = 1.0 / sum(abs(a) / (w * w) for _, _, a, w in bumps)
        sharpest = max(bumps, key=lambda b: abs(b[2]) / b[3] ** 2)
        xy = np.vstack([np.array([sharpest[:2]] * 2), rng.uniform(-0.2, 0.2, (1000, 2))])
        up = np.concatenate([[0.999 * focal, -0.999 * focal], rng.uniform(-0.999, 0.999, 1000) * focal])
        pts.append(np.column_stack([xy, height(bumps, xy[:, 0], xy[:, 1]) + up]))
    return np.vstack(pts)


@pytest.mark.parametrize("cfg", ANALYTIC + [FREEFORM] + FEATURED, ids=lambda c: f"{c['kind']}-{c.get('side', '')}-"
                         f"{len(c.get('features', []))}")
def test_compiled_query_agrees_with_the_reference(cfg):
    """fti_env.surfaces.compiled against the numpy reference within COMPILED_TOLERANCE on a dense sweep with
    random poses through the worst points (:func:`_worst_points`)."""
    rng = np.random.default_rng(21)
    worst = 0.0
    for _ in range(3):
        rotvec, position = random_pose(rng)
        frame = Frame(rotvec, position)
        surface = surface_from_config(with_pose(cfg, rotvec, position))
        pts = frame.world(_worst_points(cfg, rng))
        ref = surface.query(pts)
        closest, normal, sd = _compiled(surface, pts)
        worst = max(worst, np.max(np.abs(closest - ref.closest_m)), np.max(np.abs(normal - ref.normal)),
                    np.max(np.abs(sd - ref.signed_distance_m)))
    assert worst <= COMPILED_TOLERANCE, worst


def test_compiled_query_agrees_at_the_curvature_bound_and_at_feature_kinks():
    """The freeform at its curvature or slope bound (with and without a texture), and every feature's kinks
    on a plane and on each curved kind, within COMPILED_TOLERANCE of the reference."""
    rng = np.random.default_rng(22)
    worst = 0.0
    cases = [_freeform_at_bounds(rng, n) for n in (4, 6, 12)]
    cases.append({**_freeform_at_bounds(rng, 6), "features": [{"kind": "texture", "amplitude_m": 0.0002,
                                                                "wavelength_m": 0.05}]})
    for cfg in cases:
        surface = surface_from_config(cfg)
        pts = _worst_points(cfg, rng)
        ref = surface.query(pts)
        closest, normal, sd = _compiled(surface, pts)
        worst = max(worst, np.max(np.abs(closest - ref.closest_m)), np.max(np.abs(normal - ref.normal)),
                    np.max(np.abs(sd - ref.signed_distance_m)))
    heights = np.array([-0.004, 0.0, 0.001, 0.01])
    for feature, kinks in FEATURE_KINKS:
        x = np.concatenate([np.array(kinks)[:, None] + [-1e-9, 0.0, 1e-9]]).ravel()
        x = np.concatenate([x, np.linspace(-0.1, 0.1, 2001)])
        local = np.array([[xi, yi, zi] for xi in x for yi in (0.0, 0.03) for zi in heights])
        for base in ({"kind": "plane"}, {"kind": "cylinder", "radius_m": 0.3}, {"kind": "sphere", "radius_m": 0.4,
                                                                              "side": "bowl"}):
            surface = surface_from_config({**base, "features": [feature]})
            ref = surface.query(local)
            closest, normal, sd = _compiled(surface, local)
            worst = max(worst, np.max(np.abs(closest - ref.closest_m)), np.max(np.abs(normal - ref.normal)),
                        np.max(np.abs(sd - ref.signed_distance_m)))
    assert worst <= COMPILED_TOLERANCE, worst


def test_compiled_rows_never_depend_on_the_batch():
    """One table of rows of every kind, queried all at once, in reverse order and one row alone: the same bits."""
    from fti_env.surfaces.compiled import SurfaceTable

    rng = np.random.default_rng(23)
    cfgs = ANALYTIC + [FREEFORM] + FEATURED
    table = SurfaceTable(len(cfgs))
    surfaces = []
    for i, cfg in enumerate(cfgs):
        surfaces.append(surface_from_config(with_pose(cfg, *random_pose(rng))))
        table.set_row(i, surfaces[-1])
    rows = np.repeat(np.arange(len(cfgs)), 50)
    pts = np.vstack([s.pose.to_world(rng.uniform(-0.15, 0.15, (50, 3))) for s in surfaces])
    whole = table.query(pts, rows)
    back = table.query(pts[::-1], rows[::-1])
    for a, b in zip(whole, back):
        assert np.array_equal(a, b[::-1])
    for j in (0, 77, 333, len(rows) - 1):
        alone = table.query(pts[j:j + 1], rows[j:j + 1])
        assert all(np.array_equal(a[j], b[0]) for a, b in zip(whole, alone))
        single = SurfaceTable(1)
        single.set_row(0, surfaces[rows[j]])
        assert all(np.array_equal(a[j], b[0]) for a, b in zip(whole, single.query(pts[j:j + 1])))
