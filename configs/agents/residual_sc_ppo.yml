# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# a bounded (0.5 mm) correction to the best classical law's x_dc (agents/residual_v0.py); a = 0 is the law
# The budget used in docs/agents.md: 50000 decisions (env steps) per seed, 5 seeds, PPO, one shared core at a time.
# n_envs: 64 sub-envs on the native vector env, n_steps scaled to keep the rollout (was 2 x 512 on DummyVecEnv); the docs/agents.md runs
# predate it (issue 12.5: `python -m fti.bench train <this file>` times both)
FTI/Residual-v0:
  n_timesteps: 50000
  policy: MlpPolicy
  n_envs: 64
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.98}
  env_kwargs: {scenario: random/train, base: 'seraji_colbaugh:tuned', max_correction_m: 0.0005, control_steps_per_decision: 5}
  # start near a = 0 (the classical law or the tuned preset), std 0.22
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.5}
  n_steps: 16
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
