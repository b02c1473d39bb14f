name: random/train
description: "Training family: every controller's gains are tuned, and every agent trained, on draws from this family only"
family:
  k_e_n_per_m: [1.0e+3, 1.0e+5]          # log-uniform
  stiffness_switch_probability: 0.25
  stiffness_switch_time_fraction: [0.25, 0.75]  # the switch time / duration_s, uniform (the middle half)
  stiffness_switch_ratio: [0.5, 2.0]   # new / old k_e, log-uniform: a jump at fixed penetration scales f by it
  profiles:                            # kind: {parameter: [low, high] (uniform) | value (fixed)}; kind uniform
    flat: {}
    indent: {depth_m: [0.002, 0.01], center_m: [0.1, 0.3], half_width_m: [0.05, 0.1]}
    burr: {height_m: [0.001, 0.005], center_m: [0.1, 0.3], half_width_m: [0.05, 0.1]}
    tilt: {slope: [-0.05, 0.05]}
    sinusoid: {amplitude_m: [0.0005, 0.003], wavelength_m: [0.08, 0.2], phase_rad: [0.0, 6.283185307179586]}
    step: {height_m: [0.001, 0.003], position_m: [0.1, 0.3]}
  f_d_n: [20.0, 80.0]
  force_kinds:                         # kind: {draw parameter: [low, high] (uniform) | value (fixed)}; kind uniform
    constant: {}                       # f_d
    step: {ratio: [0.5, 1.5], switch_time_fraction: [0.4, 0.7]}       # f_d, then f_d * ratio from fraction * duration
    ramp: {ratio: [0.5, 1.5], start_fraction: 0.3, end_fraction: 0.7}  # f_d to f_d * ratio over [start, end] * duration
    sine: {amplitude_ratio: 0.2, frequency_hz: [0.2, 1.0]}             # f_d + f_d * amplitude_ratio sin(2 pi f t)
  x_e_offset_m: [-0.01, 0.01]
  x_d_depth_m: [0.001, 0.04]
  noise_probability: 0.5
  noise_std_n: [0.1, 1.0]
base:
  duration_s: 4.0
  motion: {length_m: 0.4, start_s: 0.25, end_s: 3.75, z_start_m: 0.3}
  initial: {kind: just_contact}
  control_hz: 500
  physics_hz: 2000
