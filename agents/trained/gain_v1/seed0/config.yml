algo: ppo
seed: 0
env_id: FTI/GainTuning-v1
n_timesteps: 50000
policy: MlpPolicy
n_envs: 2
normalize:
  norm_obs: true
  norm_reward: true
  gamma: 0.98
env_kwargs:
  scenario: random/train
  control_steps_per_decision: 10
policy_kwargs:
  net_arch:
  - 64
  - 64
  log_std_init: -1.0
n_steps: 512
batch_size: 256
n_epochs: 5
gamma: 0.98
gae_lambda: 0.95
learning_rate: 0.0003
clip_range: 0.2
ent_coef: 0.0
fti:
  eval_freq: 10000
  n_eval_episodes: 4
  checkpoint_freq: 50000
