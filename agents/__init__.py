"""agents: learned force-tracking controllers on top of the baselines' laws.

Importing it registers the ids built over a law:

- ``FTI/GainTuning-v0`` (:mod:`agents.gain_tuning_v0`): the action sets the Lee & Buss gains, the law
  runs inside ``step``.
"""

from gymnasium.envs.registration import register

import fti_env  # noqa: F401  (registers FTI/ForceTracking-v0, which GainTuning runs inside)

register(id="FTI/GainTuning-v0", entry_point="agents.gain_tuning_v0:GainTuningEnv")
