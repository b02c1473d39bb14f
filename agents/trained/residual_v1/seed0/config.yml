algo: ppo
seed: 0
env_id: FTI/Residual-v1
n_timesteps: 30000
policy: MlpPolicy
n_envs: 4
normalize: false
env_kwargs:
  scenario: random/train
  base: seraji_colbaugh:tuned
  boost: true
  max_boost_s: 0.1
  horizon_s: 0.3
policy_kwargs:
  net_arch:
  - 64
  - 64
  log_std_init: -1.0
n_steps: 256
batch_size: 256
n_epochs: 10
gamma: 1.0
gae_lambda: 0.95
learning_rate: 0.0003
clip_range: 0.2
ent_coef: 0.0
fti:
  eval_freq: 6000
  n_eval_episodes: 6
  checkpoint_freq: 20000
  nthread: 1
