"""The array form of every wall profile kind (``offset_array`` / ``slope_array``, used by the vector env)
against the scalar ``offset`` / ``slope``, the reference: the same bits on dense inputs, at and around
the kinks, and for odd inputs (NaN, +-inf, -0.0)."""

import math

import numpy as np
import pytest

from fti_env.wall_profile import WallProfile, profile_class, profile_kinds

CASES = [
    {"kind": "flat"},
    {"kind": "indent"}, {"kind": "indent", "depth_m": 0.003, "center_m": -0.1, "half_width_m": 0.007},
    {"kind": "burr"}, {"kind": "burr", "height_m": 0.0, "center_m": 0.31, "half_width_m": 0.5},
    {"kind": "tilt"}, {"kind": "tilt", "slope": -0.3}, {"kind": "tilt", "slope": -0.0},
    {"kind": "sinusoid"}, {"kind": "sinusoid", "amplitude_m": 0.003, "wavelength_m": 0.05, "phase_rad": -2.0},
    {"kind": "sinusoid", "amplitude_m": 0.0017, "wavelength_m": 0.9, "phase_rad": 0.4},
    {"kind": "step"}, {"kind": "step", "position_m": 0.39, "ramp_slope": 0.5}, {"kind": "step", "height_m": 0.0},
    {"kind": "step", "height_m": 0.01, "position_m": -0.2, "ramp_slope": 0.013},
]


def _inputs(profiles, infinite=True):
    rng = np.random.default_rng(7)
    s = [np.linspace(-0.6, 1.2, 20001), rng.uniform(-1.0, 1.5, 20000)]
    for p in profiles:  # each kink exactly, and its neighbouring doubles
        for k in p.kinks():
            s.append(np.array([k, np.nextafter(k, -1.0), np.nextafter(k, 2.0)]))
    s.append(np.array([0.0, -0.0, math.nan, 1e-300, -1e-300] + ([math.inf, -math.inf] if infinite else [])))
    return np.concatenate(s)


def test_every_kind_has_the_array_form():
    assert all(profile_class(k).ARRAY_FORM for k in profile_kinds())


@pytest.mark.parametrize("kind", profile_kinds())
def test_array_form_gives_the_scalar_bits(kind):
    profiles = [WallProfile.from_config(c) for c in CASES if c["kind"] == kind]
    cls = profile_class(kind)
    s = _inputs(profiles, infinite=kind != "sinusoid")
    if kind == "sinusoid":  # sin(inf) is a domain error in both forms
        for p in profiles:
            with pytest.raises(ValueError):
                p.offset(math.inf)
            with pytest.raises(ValueError):
                cls.offset_array(np.array([p.array_params()]), np.array([math.inf]))
    # every profile of the kind in one call, each row at its own s (the vector env's use)
    rows = np.array([p.array_params() for p in profiles for _ in s]).reshape(len(profiles) * len(s), -1)
    at = np.tile(s, len(profiles))
    with np.errstate(all="ignore"):
        got_offset, got_slope = cls.offset_array(rows, at), cls.slope_array(rows, at)
    want_offset = np.array([p.offset(x) for p in profiles for x in s.tolist()])
    want_slope = np.array([p.slope(x) for p in profiles for x in s.tolist()])
    assert got_offset.dtype == np.float64 and got_offset.shape == want_offset.shape
    # bit for bit: same bytes (NaN equal to NaN, -0.0 distinct from 0.0)
    assert got_offset.tobytes() == want_offset.tobytes()
    assert got_slope.tobytes() == want_slope.tobytes()
