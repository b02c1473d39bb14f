# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# residual_sc with domain randomisation switched on (agents/domain_randomization.py): payload, joint damping,
# inner-loop gains, sensor noise and bias drawn afresh at every reset
# The budget used in docs/agents.md: 50000 decisions (env steps) per seed, 5 seeds, PPO, one shared core at a time.
FTI/Residual-v0:
  n_timesteps: 50000
  policy: MlpPolicy
  n_envs: 2
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.98}
  env_kwargs:
    scenario: random/train
    base: seraji_colbaugh:tuned
    max_correction_m: 0.0005
    control_steps_per_decision: 5
    randomize: {payload_kg: [0.0, 0.5], joint_damping_scale: [0.5, 2.0], inner_gain_scale: [0.8, 1.25], sensor_noise_std_n: [0.0, 1.0], sensor_bias_n: [-0.5, 0.5]}
  # start near a = 0 (the classical law or the tuned preset), std 0.22
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.5}
  n_steps: 512
  batch_size: 256
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
# fti train only (rl_zoo3 reads the env id's key alone)
fti:
  eval_freq: 10000
  n_eval_episodes: 4
  checkpoint_freq: 50000
