"""The shipped ``configs/agents/gain_v1_ppo.yml`` for RL Baselines3 Zoo, found inside the installed package.

``python -m rl_zoo3.train --env FTI/GainTuning-v1 --gym-packages fti --conf-file agents.zoo_gain_v1_ppo``: as
:mod:`agents.zoo_ppo` (RL Zoo imports a ``--conf-file`` that is not a path as a module and reads its
``hyperparams``), for the current gain-scheduling id; without fti's own key, and from a wheel too.
"""

from fti_env.config_files import config_path, read_yaml

hyperparams = {key: value for key, value in read_yaml(config_path("agents", "gain_v1_ppo.yml")).items()
               if key != "fti"}
