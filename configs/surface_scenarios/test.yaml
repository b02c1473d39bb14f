# The surface task's test family: surface/train's kinds, wider on every axis (stiffness, friction, curvature,
# tilt, offset, delay, speed, force, standoff).
name: surface/test
description: "Surface task, test family: wider than surface/train on every axis"
family:
  surfaces:
    plane: {}
    cylinder: {radius_m: [0.3, 2.0], side: [convex, concave]}
    sphere: {radius_m: [0.3, 2.0], side: [dome, bowl]}
    freeform: {n_bumps: 3, extent_m: 0.12, height_m: [-0.012, 0.012], width_m: [0.05, 0.12]}
  feature_probability: 0.5
  features:
    burr: {height_m: [0.001, 0.004], center_m: [-0.06, 0.06], half_width_m: [0.015, 0.05]}
    indent: {depth_m: [0.001, 0.004], center_m: [-0.06, 0.06], half_width_m: [0.015, 0.05]}
    step: {height_m: [0.001, 0.003], position_m: [-0.06, 0.06], ramp_slope: 0.1}
    texture: {amplitude_m: [0.0002, 0.0008], wavelength_m: [0.03, 0.08]}
  position_jitter_m: 0.03
  normal_tilt_rad: [0.0, 0.3]
  surface_error: {offset_m: [-0.015, 0.015], tilt_rad: [0.0, 0.17], curvature_scale: [0.67, 1.5]}
  strokes:
    straight: {length_m: [0.08, 0.25]}
    arc: {length_m: [0.08, 0.25], radius_m: [0.12, 0.4]}
    raster: {length_m: [0.04, 0.1], passes: 2, pitch_m: [0.015, 0.04]}
  speed_m_s: [0.08, 0.25]
  f_d_n: [10.0, 80.0]
  force_kinds:
    constant: {}
    step: {ratio: [0.5, 1.5], switch_time_fraction: [0.3, 0.8]}
    ramp: {ratio: [0.5, 1.5], start_fraction: 0.3, end_fraction: 0.7}
    sine: {amplitude_ratio: 0.3, frequency_hz: [0.2, 2.0]}
  x_d_depth_m: [0.003, 0.03]
  k_e_n_per_m: [1.0e+3, 1.0e+5]
  stiffness_switch_probability: 0.3
  stiffness_switch_ratio: [0.4, 2.5]
  damping_n_s_per_m: [0.0, 60.0]
  mu: [0.0, 0.6]
  sensor_delay_steps: [0, 4]
  noise_probability: 0.6
  noise_std_n: [0.1, 2.0]
  standoff_probability: 0.8
  standoff_m: [0.001, 0.03]
base:
  duration_s: 6.0
  control_hz: 500
  physics_hz: 2000
