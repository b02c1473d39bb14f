# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# n_envs: 8 sub-envs on the native vector env, gradient_steps 8 per env step (train_freq 1): one update per
# decision, as with n_envs 1 (issue 12.5: `python -m fti.bench train configs/agents/sac.yml sac` times both)
FTI/GainTuning-v0:
  n_timesteps: 40000         # SAC updates every step: about 15 minutes on one core (see README)
  policy: MlpPolicy
  n_envs: 8
  normalize: {norm_obs: true, norm_reward: false}
  env_kwargs: {scenario: random/train, control_steps_per_decision: 10}
  # the action spans about 5 decades of gain per unit: explore with gSDE from a small std around the centre
  # (the tuned preset), also during warm-up, instead of SB3's uniform random warm-up actions
  policy_kwargs: {net_arch: [64, 64], log_std_init: -3.0}
  use_sde: true
  use_sde_at_warmup: true
  learning_rate: 3.0e-4
  buffer_size: 100000
  learning_starts: 1000
  batch_size: 256
  tau: 0.005
  gamma: 0.98
  train_freq: 1
  gradient_steps: 8
  ent_coef: auto
# fti train only (rl_zoo3 reads the env id's key alone)
fti:
  eval_freq: 10000
  n_eval_episodes: 12
  checkpoint_freq: 10000
