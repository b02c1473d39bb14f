# RL-Zoo format: the top-level key is the env id and holds only what `python -m rl_zoo3.train` reads
# (policy_kwargs and normalize are mappings, never evaluated strings); fti's own settings sit under `fti`.
# FTI/Residual-v1 (agents/residual_v1.py): seraji_colbaugh:tuned with a policy-set approach boost during the
# first contact (push factor B, stop fraction phi; a = 0 is B = 3, phi = 0.6), one decision per control step
# while the boost is on, then the law alone (the rest's reward in the final step).
# Budget (docs/agents.md "Residual v1"): 30000 decisions (env steps) per seed, 5 seeds, PPO, DummyVecEnv
# (faster here than v1's native vector env, whose step waits for the longest decision window in the batch:
# agents/train.py DUMMY_VEC_ENV_IDS), torch 1 thread, two seeds at a time on the shared 2-core machine.
# horizon_s 0.3: the reward stops at 0.3 s in training (the first contact and its settling; after it the law
# alone, hardly changed by the boost: only variance); evaluation (fti eval --policy) plays whole episodes.
# gamma 1: the return is the score's squared error summed over the episode (no discount), the rest's reward
# arrives in the last decision. Features are O(1) by fixed scales: no observation normalisation.
FTI/Residual-v1:
  n_timesteps: 30000
  policy: MlpPolicy
  n_envs: 4
  normalize: false
  env_kwargs: {scenario: random/train, base: 'seraji_colbaugh:tuned', boost: true, max_boost_s: 0.1, horizon_s: 0.3}
  # start at a = 0 (B = 3, phi = 0.6), std 0.37 (B +- 0.74, phi +- 0.11)
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}
  n_steps: 256
  batch_size: 256
  n_epochs: 10
  gamma: 1.0
  gae_lambda: 0.95
  learning_rate: 3.0e-4
  clip_range: 0.2
  ent_coef: 0.0
# fti train only (rl_zoo3 reads the env id's key alone)
fti:
  eval_freq: 6000
  n_eval_episodes: 6
  checkpoint_freq: 20000
