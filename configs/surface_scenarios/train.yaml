# The surface task's training family (fti_env.surface_scenario.SurfaceFamily): every surface kind, with or
# without a feature, a true surface offset, tilted and bent from the nominal one, friction, contact damping,
# a sensor delay, and a start in contact or at a standoff. Ranges are uniform unless noted.
name: surface/train
description: "Surface task, training family: gains are tuned and agents trained on draws from it only"
family:
  surfaces:                           # kind: {parameter: [low, high] | [choice, ...]}; kind uniform
    plane: {}
    cylinder: {radius_m: [0.4, 1.5], side: [convex, concave]}
    sphere: {radius_m: [0.4, 1.5], side: [dome, bowl]}
    freeform: {n_bumps: 3, extent_m: 0.1, height_m: [-0.008, 0.008], width_m: [0.05, 0.1]}
  feature_probability: 0.4
  features:                           # one kind, uniform; its coordinate s runs along the stroke from the part's origin
    burr: {height_m: [0.001, 0.003], center_m: [-0.05, 0.05], half_width_m: [0.02, 0.05]}
    indent: {depth_m: [0.001, 0.003], center_m: [-0.05, 0.05], half_width_m: [0.02, 0.05]}
    step: {height_m: [0.001, 0.002], position_m: [-0.05, 0.05], ramp_slope: 0.1}
    texture: {amplitude_m: [0.0002, 0.0006], wavelength_m: [0.04, 0.08]}
  position_jitter_m: 0.02             # the part's origin within +-this of (0.4, 0, 0.42) m per axis
  normal_tilt_rad: [0.0, 0.2]         # the nominal normal tilted from -x
  surface_error: {offset_m: [-0.01, 0.01], tilt_rad: [0.0, 0.1], curvature_scale: [0.8, 1.25]}
  strokes:
    straight: {length_m: [0.1, 0.2]}
    arc: {length_m: [0.1, 0.2], radius_m: [0.15, 0.3]}
    raster: {length_m: [0.05, 0.08], passes: 2, pitch_m: [0.02, 0.03]}
  speed_m_s: [0.1, 0.2]
  f_d_n: [20.0, 60.0]
  force_kinds:
    constant: {}
    step: {ratio: [0.5, 1.5], switch_time_fraction: [0.4, 0.7]}
    ramp: {ratio: [0.5, 1.5], start_fraction: 0.3, end_fraction: 0.7}
    sine: {amplitude_ratio: 0.2, frequency_hz: [0.2, 1.0]}
  x_d_depth_m: [0.005, 0.02]
  k_e_n_per_m: [3.0e+3, 3.0e+4]       # log-uniform
  stiffness_switch_probability: 0.2
  stiffness_switch_ratio: [0.5, 2.0]  # log-uniform
  damping_n_s_per_m: [0.0, 30.0]
  mu: [0.0, 0.4]
  sensor_delay_steps: [0, 2]          # integer, uniform
  noise_probability: 0.5
  noise_std_n: [0.1, 1.0]
  standoff_probability: 0.7
  standoff_m: [0.001, 0.02]
base:
  duration_s: 5.0
  control_hz: 500
  physics_hz: 2000
