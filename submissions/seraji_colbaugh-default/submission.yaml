# An example submission, made by following docs/submitting.md: a classical law with gains that are not on
# the leaderboard (the leaderboard ranks seraji_colbaugh:tuned; this is its hand-set default preset).
name: seraji_colbaugh-default
authors:
  - fti maintainers
method: >-
  Seraji & Colbaugh's adaptive impedance law (force tracking with an online estimate of the wall's
  stiffness and position), with its hand-set default gains (m, b, k) = (1 kg, 1000 N s/m, 100 N/m).
controller: seraji_colbaugh:default
code: baselines/seraji_colbaugh.py
model: null
config:
  preset: default
  gains:
    m_kg: 1.0
    b_n_s_per_m: 1000.0
    k_n_per_m: 100.0
    k_e0_n_per_m: 100000.0
    sigma_k0_n_per_m: 100000.0
    sigma_c0_n: 10.0
    sigma_f_n: 0.1
    q_k_n_per_m_sqrt_s: 1000.0
    q_c_n_sqrt_s: 10.0
    f_contact_n: 1.0
    k_e_min_n_per_m: 300.0
    discretization: zoh
training_budget: none (a classical law with hand-set gains; no training, no tuning)
results:
  - paper.json
command: fti eval seraji_colbaugh:default --suite paper --no-traces --out submissions/seraji_colbaugh-default/paper.json
