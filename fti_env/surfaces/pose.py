"""A rigid pose in the world frame: where a surface's local frame sits and how it is turned.

``to_local`` and ``to_world`` act on arrays of N points (N, 3). The products are written out
component by component (no BLAS matmul), so a row's bits never depend on N or its neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from fti_env.validation import ConfigError, as_float, check_keys, float_list

#: bound on each position component (m): far beyond the arm's reach, only to refuse nonsense
MAX_POSITION_M = 10.0
#: how far from orthonormal a given rotation matrix may be (max abs entry of R^T R - I)
MATRIX_TOLERANCE = 1e-6


def apply_matrix(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``v @ m.T`` for v (N, 3), written per component so each row is computed alone."""
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    out = np.empty((len(v), 3))
    for i, (a, b, c) in enumerate(m.tolist()):
        out[:, i] = a * x + b * y + c * z
    return out


def _as_rotation(rotation: Any) -> Rotation:
    """A scipy Rotation from a Rotation, a rotation vector (3,) in rad or a proper 3x3 matrix."""
    if isinstance(rotation, Rotation):
        return rotation
    r = np.asarray(rotation, dtype=float)
    if r.shape == (3,):
        return Rotation.from_rotvec(r)
    if r.shape == (3, 3):
        return Rotation.from_matrix(r)
    raise ValueError(f"rotation: expected a rotation vector (3,) or a 3x3 matrix, got shape {r.shape}")


@dataclass(frozen=True, eq=False)
class Pose:
    """``position_m`` (3,): the local origin in the world; ``matrix`` (3, 3): local -> world rotation
    (its columns are the local x, y, z axes in the world)."""

    position_m: np.ndarray
    matrix: np.ndarray

    @classmethod
    def make(cls, position_m: Any = (0.0, 0.0, 0.0), rotation: Any = (0.0, 0.0, 0.0)) -> "Pose":
        """From a position (3,) and a rotation: a scipy Rotation, a rotation vector (rad) or a 3x3 matrix."""
        p = np.array(position_m, dtype=float).reshape(3)
        m = _as_rotation(rotation).as_matrix()
        p.setflags(write=False)
        m.setflags(write=False)
        return cls(p, m)

    @property
    def rotation(self) -> Rotation:
        return Rotation.from_matrix(self.matrix)

    @property
    def normal(self) -> np.ndarray:
        """The local +z axis in the world (the outward normal at a surface's local origin)."""
        return self.matrix[:, 2].copy()

    def to_local(self, points_m: np.ndarray) -> np.ndarray:
        """World points (N, 3) -> local coordinates: R^T (x - p)."""
        return apply_matrix(self.matrix.T, points_m - self.position_m)

    def to_world(self, local_m: np.ndarray) -> np.ndarray:
        """Local points (N, 3) -> world: p + R q."""
        return apply_matrix(self.matrix, local_m) + self.position_m

    def rotate(self, local_vectors: np.ndarray) -> np.ndarray:
        """Local vectors (N, 3) -> world vectors: R v."""
        return apply_matrix(self.matrix, local_vectors)

    def moved(self, rotation: Any, pivot_m: Any, translation_m: Any = (0.0, 0.0, 0.0)) -> "Pose":
        """This pose turned by ``rotation`` about the world point ``pivot_m``, then shifted by ``translation_m``."""
        r = _as_rotation(rotation).as_matrix()
        pivot = np.asarray(pivot_m, dtype=float)
        p = pivot + r @ (self.position_m - pivot) + np.asarray(translation_m, dtype=float)
        return Pose.make(p, r @ self.matrix)

    # ------------------------------------------------------------------ config
    @classmethod
    def from_config(cls, cfg: Any, field_name: str = "surface.pose") -> "Pose":
        """``{position_m: [x, y, z], rotvec_rad: [rx, ry, rz]}`` or ``{position_m, matrix: [[...] x 3]}``
        (a proper rotation: orthonormal within MATRIX_TOLERANCE, determinant +1). Both rotation keys are
        optional but exclusive; none is the identity."""
        cfg = check_keys(field_name, {} if cfg is None else cfg, ["position_m", "rotvec_rad", "matrix"])
        position = float_list(f"{field_name}.position_m", cfg.get("position_m", [0.0, 0.0, 0.0]), length=3)
        for i, x in enumerate(position):
            as_float(f"{field_name}.position_m[{i}]", x, low=-MAX_POSITION_M, high=MAX_POSITION_M)
        if "rotvec_rad" in cfg and "matrix" in cfg:
            raise ConfigError(f"{field_name}: give either 'rotvec_rad' or 'matrix', not both")
        if "matrix" in cfg:
            rows = cfg["matrix"]
            if not isinstance(rows, (list, tuple)) or len(rows) != 3:
                raise ConfigError(f"{field_name}.matrix: expected 3 rows of 3 numbers, got {rows!r}")
            m = np.array([float_list(f"{field_name}.matrix[{i}]", row, length=3) for i, row in enumerate(rows)])
            error = float(np.max(np.abs(m.T @ m - np.eye(3))))
            if error > MATRIX_TOLERANCE:
                raise ConfigError(f"{field_name}.matrix: not orthonormal (max |R^T R - I| = {error:g}, "
                                  f"allowed <= {MATRIX_TOLERANCE:g}), got {m.tolist()}")
            if np.linalg.det(m) < 0.0:
                raise ConfigError(f"{field_name}.matrix: a reflection (determinant -1), not a rotation: {m.tolist()}")
            return cls.make(position, m)
        rotvec = float_list(f"{field_name}.rotvec_rad", cfg.get("rotvec_rad", [0.0, 0.0, 0.0]), length=3)
        return cls.make(position, np.array(rotvec))

    def to_config(self) -> dict:
        return {"position_m": self.position_m.tolist(), "rotvec_rad": self.rotation.as_rotvec().tolist()}


def parse_point(field_name: str, value: Any) -> np.ndarray:
    """A world point [x, y, z] (m) within MAX_POSITION_M per component."""
    xyz = float_list(field_name, value, length=3)
    return np.array([as_float(f"{field_name}[{i}]", x, low=-MAX_POSITION_M, high=MAX_POSITION_M)
                     for i, x in enumerate(xyz)])

