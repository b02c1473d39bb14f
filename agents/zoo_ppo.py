"""The shipped ``configs/agents/ppo.yml`` for RL Baselines3 Zoo, found inside the installed package.

``python -m rl_zoo3.train --env FTI/GainTuning-v0 --gym-packages fti --conf-file agents.zoo_ppo``: RL Zoo
imports a ``--conf-file`` that is not a ``.yml`` or ``.py`` path as a module and reads its ``hyperparams``
(env id -> settings). These are the settings ``--conf-file configs/agents/ppo.yml`` reads in a checkout,
without fti's own key (RL Zoo reads the env id's key alone), and work from a wheel too.
"""

from fti_env.config_files import config_path, read_yaml

hyperparams = {key: value for key, value in read_yaml(config_path("agents", "ppo.yml")).items() if key != "fti"}
