algo: ppo
seed: 3
env_id: FTI/ForceTracking-v1
n_timesteps: 500000
policy: MlpPolicy
n_envs: 8
normalize:
  norm_obs: true
  norm_reward: true
  gamma: 0.99
env_kwargs:
  scenario: random/train
  normalize_obs: true
policy_kwargs:
  net_arch:
  - 64
  - 64
  log_std_init: -3.0
n_steps: 256
batch_size: 512
n_epochs: 5
gamma: 0.99
gae_lambda: 0.95
learning_rate: 0.0003
clip_range: 0.2
ent_coef: 0.0
fti:
  eval_freq: 100000
  n_eval_episodes: 4
  checkpoint_freq: 500000
