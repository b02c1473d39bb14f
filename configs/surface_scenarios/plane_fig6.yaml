# Today's task as a surface scenario: paper/fig6 (Lee & Buss 2008, Fig. 6) on a plane with outward normal -x at
# x = 0.4 m (the wall), no friction, no delay, a contact start, the 0.4 m move up over 0.5 .. 9.5 s.
name: surface/plane_fig6
description: "paper/fig6 as the surface task's special case: plane normal -x, mu = 0, no delay, contact start"
surface:
  kind: plane
  pose: {position_m: [0.4, 0.0, 0.3], matrix: [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]}
stroke: {kind: straight, length_m: 0.4, speed_m_s: 0.08333333333333333, start_s: 0.5}
force: {kind: constant, f_d_n: 50.0}
x_d_depth_m: 0.02
contact:
  stiffness: {kind: constant, k_e_n_per_m: 1.0e+4}
initial: {kind: just_contact}
duration_s: 10.0
control_hz: 500
physics_hz: 2000
sensor: ideal
