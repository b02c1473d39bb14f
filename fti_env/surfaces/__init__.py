"""Surfaces in three dimensions, on arrays: closest point, outward normal, signed distance and
principal curvatures for N query points at once.

``surface.query(points_m)`` takes world points (N, 3) and returns a :class:`SurfaceQuery` of arrays
(closest_m (N, 3), normal (N, 3), signed_distance_m (N,), curvature_1_per_m (N, 2) as k1 >= k2,
direction_1 (N, 3)). Everything is elementwise over rows (no BLAS products; an iteration stops a row
by that row's own test), so a row's bits never depend on N or on its neighbours.

API:
- ``surface_from_config(cfg, field_name="surface", tool_radius_m=0.01) -> Surface`` (every field checked);
- ``Surface.query(points_m) -> SurfaceQuery``, ``.signed_distance_m(points_m)``, ``.to_config()``,
  ``.scaled(curvature_scale)``, ``.with_pose(pose)``, ``.local_height_m(x, y)``,
  ``.max_abs_curvature_1_per_m()``; kinds ``Plane``, ``Cylinder``, ``Sphere``, ``Freeform``, and
  ``Featured(base, features)``; ``Pose.make(position_m, rotation)`` (rotation vector, 3x3 matrix or a
  scipy Rotation);
- ``Freeform.draw_config(rng, n_bumps, extent_m, height_m=(lo, hi), width_m=(lo, hi)) -> dict``;
- the true surface: ``ErrorRanges.from_config(cfg)``, ``draw_error(ranges, rng, nominal, pivot_m)``,
  ``true_surface(nominal, error)``, ``draw_true_surface(nominal, ranges, rng, pivot_m) -> (Surface, SurfaceError)``;
- drawing: ``render_geoms(surface, half_extent_m, thickness_m, resolution) -> list[dict]`` and
  ``mjcf(geoms) -> (asset_xml, worldbody_xml)``.

Conventions:
- **Local frame.** Each kind sits in the local frame of its pose. The analytic kinds pass through the
  local origin with outward normal +z there, so a pose places the part by one point of its surface
  and the direction of free space at it; a freeform is a height field over the local plane z = 0
  (at the origin it stands h(0, 0) above it). The pose is ``position_m`` (the origin in the world)
  and a rotation (a rotation vector ``rotvec_rad`` or a 3x3 ``matrix``, local -> world).
- **Signed distance** positive outside, in free space on the tool's side; negative inside the part.
  ``closest_m + signed_distance_m * normal`` is the query point.
- **Normal** unit, outward (into free space).
- **Curvature** positive where the surface bends away from the tool (the outside of a dome: +1/R),
  negative where it bends toward it (the inside of a bowl: -1/R); mean curvature (k1 + k2) / 2.
- **Medial axis** (the cylinder's axis, the sphere's centre): the normal there (within 1e-12 radius)
  is the pose's +z.

| kind     | parameters (SI) [defaults]                          | surface in the local frame                  | coordinates (u, v) for features   | k1, k2 |
|----------|-----------------------------------------------------|---------------------------------------------|-----------------------------------|--------|
| plane    | -                                                   | z = 0                                       | (x, y)                            | 0, 0 |
| cylinder | radius_m [0.2], side convex / concave [convex]      | axis parallel to y through (0, 0, -sigma R) | (arc length around the axis, y)   | convex 1/R, 0; concave 0, -1/R |
| sphere   | radius_m [0.2], side dome / bowl [dome]             | centre (0, 0, -sigma R)                     | (R * angle about y, R * latitude) | dome 1/R, 1/R; bowl -1/R, -1/R |
| freeform | bumps: [{x_m, y_m, height_m, width_m}, ...]         | z = sum_k height_k exp(-r_k^2 / (2 width_k^2)) | (x, y) of the closest point     | from h's Hessian |

(sigma = +1 convex / dome, -1 concave / bowl.) Every kind takes ``pose`` and ``features``: a list of
burr, indent, step and texture perturbations along the normal (:mod:`fti_env.surfaces.features`, which
states what is exact for them and what first order).

Bounds (each a ConfigError naming the field, the value and the bound): radius_m in [0.005, 100] m, a
concave radius above the tool radius (a parameter, default the arm's tool tip, 0.01 m); position
components within +-10 m; a rotation matrix orthonormal within 1e-6 with determinant +1; a freeform
has 1 to 64 bumps, centres within +-2 m, heights within +-0.1 m, widths in [0.01, 2] m, the curvature
bound sum |height| / width^2 at most min(20 1/m, 1 / tool radius) and the slope bound
e^-0.5 sum |height| / width at most 1.

**Freeform tolerance.** The closest point is found by safeguarded Newton steps from the vertical
projection (at most 12; 5 reached machine precision everywhere measured; :mod:`fti_env.surfaces.freeform`).
Stated and tested: within the focal distance 1 / (curvature bound) of the surface (5 cm at the bound
20 1/m), the closest point, the unit normal and the signed distance agree with an independent
minimisation (scipy BFGS, then MINPACK on the stationarity equations) to 1e-12 m (|normal - exact|
<= 1e-12), and the answer is the global closest point (no point of a dense grid around the query is
nearer). Measured by ``tests/test_surface.py`` on random freeforms at the curvature or slope bound:
3 x 2,000 queries up to 0.999 of the focal distance above and below, plus the worst points (over and
under the sharpest bump at 0.999 of the focal distance), up to 62 per surface against the
minimisation: worst 3e-17 m in the closest point, 2e-16 in the normal, 1.4e-17 m in the signed
distance, and a stationarity residual |(q - closest) x normal| of 2e-17 m over all of them. Beyond
the focal distance (tested to 3x) the closest point may be non-unique (the medial axis); the answer
is then still a stationary point of the distance: on the surface, with the normal parallel to the
query minus the closest point (residual < 1e-12 m).

The nominal and the true surface: :mod:`fti_env.surfaces.uncertainty`. Drawing: :mod:`fti_env.surfaces.render`.
A compiled second path for one point per row on rows of different surfaces (closest point, normal, signed
distance; what the task's contact queries every control step), within a stated, tested 1e-12 of this
reference: :mod:`fti_env.surfaces.compiled`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fti_env.surfaces.analytic import Cylinder, Plane, Sphere
from fti_env.surfaces.base import TOOL_RADIUS_M, Surface, SurfaceQuery
from fti_env.surfaces.features import Feature, Featured, check_features, feature_kinds
from fti_env.surfaces.freeform import Freeform
from fti_env.surfaces.pose import Pose
from fti_env.surfaces.render import mjcf, render_geoms
from fti_env.surfaces.uncertainty import ErrorRanges, SurfaceError, draw_error, draw_true_surface, true_surface
from fti_env.validation import ConfigError, check_keys, choice, positive

KINDS: dict[str, type] = {cls.kind: cls for cls in (Plane, Cylinder, Sphere, Freeform)}


def surface_kinds() -> tuple[str, ...]:
    return tuple(KINDS)


def surface_from_config(cfg: Any, field_name: str = "surface", tool_radius_m: float = TOOL_RADIUS_M) -> Surface:
    """Build a surface from ``{kind, pose, features, <the kind's parameters>}``, every field checked."""
    tool_radius_m = positive("tool_radius_m", tool_radius_m)
    if not isinstance(cfg, Mapping) or "kind" not in cfg:
        raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(KINDS)})")
    cls = KINDS[choice(f"{field_name}.kind", cfg["kind"], list(KINDS))]
    raw = check_keys(field_name, cfg, ["kind", "pose", "features", *cls.PARAMS])
    pose = Pose.from_config(raw.get("pose"), f"{field_name}.pose")
    surface = cls.from_params(raw, pose, field_name, tool_radius_m)
    features_cfg = raw.get("features") or []
    if not isinstance(features_cfg, (list, tuple)):
        raise ConfigError(f"{field_name}.features: expected a list of features, got {features_cfg!r}")
    features = tuple(Feature.from_config(f, f"{field_name}.features[{i}]") for i, f in enumerate(features_cfg))
    if not features:
        return surface
    check_features(surface, features, f"{field_name}.features", tool_radius_m)
    return Featured(surface, features)


__all__ = ["Cylinder", "ErrorRanges", "Feature", "Featured", "Freeform", "KINDS", "Plane", "Pose", "Sphere",
           "Surface", "SurfaceError", "SurfaceQuery", "TOOL_RADIUS_M", "draw_error", "draw_true_surface",
           "feature_kinds", "mjcf", "render_geoms", "surface_from_config", "surface_kinds", "true_surface"]
