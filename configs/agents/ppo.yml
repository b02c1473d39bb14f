# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# n_envs: 64 sub-envs on the native vector env, n_steps scaled to keep the rollout (was 4 x 256 on DummyVecEnv); the docs/agents.md runs
# predate it (issue 12.5: `python -m fti.bench train <this file>` times both)
FTI/GainTuning-v0:
  n_timesteps: 150000        # about 15 minutes on one core of the 2-core CI machine (see README)
  policy: MlpPolicy
  n_envs: 64
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.98}
  env_kwargs: {scenario: random/train, control_steps_per_decision: 10}
  # the action spans about 5 decades of gain per unit: start near the centre (the tuned preset), std 0.08
  policy_kwargs: {net_arch: [64, 64], log_std_init: -2.5}
  n_steps: 16
  batch_size: 256
  n_epochs: 10
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
# fti train only (rl_zoo3 reads the env id's key alone)
fti:
  eval_freq: 25000
  n_eval_episodes: 12
  checkpoint_freq: 25000
