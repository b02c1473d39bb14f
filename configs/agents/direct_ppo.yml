# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# direct: the policy sets x_dc itself every control step on helper A's ForceTracking-v1 (normalised observation,
# a termination penalty that ending early never pays); agents/direct.py runs it as a controller.
# The budget used in docs/agents.md: 500000 control steps per seed, 5 seeds, PPO on the native vector env (8 envs).
# n_envs: 64 sub-envs on the native vector env, n_steps scaled to keep the rollout (was 8 x 256); the docs/agents.md runs
# predate it (issue 12.5: `python -m fti.bench train <this file>` times both)
FTI/ForceTracking-v1:
  n_timesteps: 500000
  policy: MlpPolicy
  n_envs: 64
  normalize: {norm_obs: true, norm_reward: true, gamma: 0.99}
  env_kwargs: {scenario: random/train, normalize_obs: true}
  # x_dc is a * 0.2 m: std 0.05 is 1 cm of offset, i.e. 100 N on a 1e4 N/m wall
  policy_kwargs: {net_arch: [64, 64], log_std_init: -3.0}
  n_steps: 32
  batch_size: 512
  n_epochs: 5
  gamma: 0.99
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
# fti train only (rl_zoo3 reads the env id's key alone)
fti:
  eval_freq: 100000
  n_eval_episodes: 4
  checkpoint_freq: 500000
