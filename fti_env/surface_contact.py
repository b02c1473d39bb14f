"""How the true surface pushes on the tool sphere, on arrays of N rows: a normal spring with optional
damping along the true local normal, and regularised Coulomb friction.

**Normal force.** ``f_n = max(0, k_e(t) p + b_c dp/dt)`` with ``p = r - sd(c)`` the penetration of the tool
sphere (centre c, radius r, ``sd`` the true surface's signed distance) along the true outward normal n at
the closest point. MuJoCo applies it at every physics substep through the ``wall_spring`` affine actuator on
the site ``tool_center`` (:mod:`fti_env.surface_model`): once per control step the env writes the true
surface's tangent plane at the closest point ``c0`` to the sphere's centre (:func:`tangent_plane`):
gear ``-n`` (so the length is ``L = -n . c``), bias ``(k_e (-n . c0 - r), -k_e, -b_c)``, and the actuator's
force range ``[-1e9, 0]`` makes it push only. A plane with normal -x is today's flat wall exactly (gear
``(1, 0, 0)``, ``c = x_e - r`` for the sphere's centre, :mod:`fti_env.contact`).

The damping term is switched on only for rows in contact at the control instant, so an approaching tool
feels no force before it touches (its ``b_c dp/dt`` would be positive ahead of the surface); where contact
begins inside a period the damping starts at the next instant, and on leaving, the force range clips the
pull it would give. Within a period the surface is its tangent plane: for a tool that moves ``delta`` along
it per period (``delta = v T``, 0.4 mm at 0.2 m/s and 2 ms), the true surface departs from the plane by at most
``kappa delta^2 / 2`` (kappa the largest |curvature| there), a force error of at most ``k_e kappa delta^2 / 2``:
8e-3 N at k_e = 1e4 N/m and kappa = 10 1/m; at a feature's kink (slope jump ``Delta s``) at most
``k_e Delta s delta`` (0.4 N for a 0.1 slope jump at 1e4 N/m) for the one period that crosses it.
A stiffness switch takes effect at the first control instant at or after it (within one period).

**Friction.** Coulomb's law, regularised so that it is a smooth function of the sliding velocity:
``f_t = -mu f_n v_t / sqrt(|v_t|^2 + v_eps^2)``, ``v_t`` the tool centre's velocity minus its part along n. At
``|v_t| >> v_eps`` its magnitude is ``mu f_n`` (0.99 mu f_n at 7 v_eps) against the sliding; near stick it is
a viscous damping ``mu f_n / v_eps`` (no true sticking: the regularisation's known cost). It acts at the
contact point ``c - r n``, so it also twists the tool: :func:`friction_wrench` gives the force and the torque
about the tool body's centre of mass, applied through ``xfrc_applied``. MuJoCo's actuators cannot make a
force whose direction follows the velocity, so the friction is either **held over the control period**
(computed at the control instant, ``friction_update="period"``, the default) or **refreshed before every
substep** (``"substep"``, each substep stepped on its own, the tangent plane refreshed too). The held force
errs by at most ``mu (|Delta f_n| + f_n |Delta v_t| / v_eps)`` over a period, and rule 8 of
:mod:`fti_env.surface_scenario` keeps the held near-stick damping stable.

Measured, held over the period against refreshed every substep (k_e = 2e4 N/m, f_n about 62 N, a 0.2 m
stroke at 0.2 m/s peak, 2.5 s, the same zero action): the normal force differs by at most 2.2e-3 N on a
convex cylinder and 2.4e-3 N in a bowl of radius 0.3 m without friction (the tangent-plane bound above gives
5.3e-3 N there), 0 on a plane; with mu = 0.5 (v_eps = 0.02 m/s) the normal force by at most 9.1e-3 N and the
friction force by at most 0.17 N of its 31 N. ``"period"`` is the default: ``"substep"`` costs a MuJoCo batch
call and a surface query per substep instead of per control step.
"""

from __future__ import annotations

import math

from numba import njit

FRICTION_UPDATES = ("period", "substep")


@njit(nogil=True, cache=True, error_model="numpy")
def contact_row(k_e, b_c, mu, v_eps, radius_m, closest, normal, sd, c, v, com, gear, bias, xfrc, f_t):
    """One row's contact at the current state: writes the spring actuator's ``gear`` (6,) and ``bias`` (>= 3,)
    for the tangent plane at ``closest`` (3,) with outward ``normal`` (3,), the friction wrench into ``xfrc``
    (6,, about the tool's centre of mass ``com``) and the friction force into ``f_t`` (3,); returns
    (f_n, p). ``sd`` is the sphere centre's signed distance, ``c`` and ``v`` its position and velocity.

    - penetration ``p = r - sd``, ``dp/dt = -n . v``; damping only where ``p > 0`` (module docstring);
    - ``f_n = max(0, k_e p + b_c dp/dt)`` where ``p > 0``, else 0;
    - gear ``-n``, bias ``(k_e (-n . c0 - r), -k_e, -b_c)``: MuJoCo's ``min(0, b0 + b1 L + b2 dL/dt)`` along it;
    - ``f_t = -mu f_n v_t / sqrt(|v_t|^2 + v_eps^2)``, ``v_t = v - (v . n) n``, at ``c - r n``."""
    n0, n1, n2 = normal[0], normal[1], normal[2]
    p = radius_m - sd
    p_dot = -(v[0] * n0 + v[1] * n1 + v[2] * n2)
    b = b_c if p > 0.0 else 0.0
    f_n = 0.0
    if p > 0.0:
        f_n = max(0.0, k_e * p + b * p_dot)
    gear[0], gear[1], gear[2] = -n0, -n1, -n2
    bias[0] = k_e * (-(n0 * closest[0] + n1 * closest[1] + n2 * closest[2]) - radius_m)
    bias[1] = -k_e
    bias[2] = -b
    vn = v[0] * n0 + v[1] * n1 + v[2] * n2
    t0, t1, t2 = v[0] - vn * n0, v[1] - vn * n1, v[2] - vn * n2
    scale = mu * f_n / math.sqrt(t0 * t0 + t1 * t1 + t2 * t2 + v_eps * v_eps)
    f0, f1, f2 = -scale * t0, -scale * t1, -scale * t2
    f_t[0], f_t[1], f_t[2] = f0, f1, f2
    a0, a1, a2 = c[0] - radius_m * n0 - com[0], c[1] - radius_m * n1 - com[1], c[2] - radius_m * n2 - com[2]
    xfrc[0], xfrc[1], xfrc[2] = f0, f1, f2
    xfrc[3] = a1 * f2 - a2 * f1
    xfrc[4] = a2 * f0 - a0 * f2
    xfrc[5] = a0 * f1 - a1 * f0
    return f_n, p
