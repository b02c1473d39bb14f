"""agents: learned force-tracking controllers on top of the baselines' laws.

Importing it registers the ids built over a law:

- ``FTI/GainTuning-v0`` (:mod:`agents.gain_tuning_v0`): the action sets the Lee & Buss gains, the law
  runs inside ``step`` (frozen);
- ``FTI/GainTuning-v1`` (:mod:`agents.gain_tuning_v1`): v0 plus an online k_e estimate and the loop
  speed against its sampled limit, as features and as an action axis;
- ``FTI/Residual-v0`` (:mod:`agents.residual_v0`): a bounded correction to a classical law's x_dc;
- ``FTI/Residual-v1`` (:mod:`agents.residual_v1`): SC tuned with a policy-set approach boost (push factor,
  stop fraction) during the first contact; the rest of the episode is SC.

Each has a native vector env (:mod:`agents.decision_vector_env`); Residual-v1's sub-envs take different
numbers of decisions per episode, each stepping until its own window closes.
"""

from gymnasium.envs.registration import register

import fti_env  # noqa: F401  (registers FTI/ForceTracking-v0, which GainTuning runs inside)

register(id="FTI/GainTuning-v0", entry_point="agents.gain_tuning_v0:GainTuningEnv",
         vector_entry_point="agents.decision_vector_env:gain_tuning_v0")
register(id="FTI/GainTuning-v1", entry_point="agents.gain_tuning_v1:GainTuningV1Env",
         vector_entry_point="agents.decision_vector_env:gain_tuning_v1")
register(id="FTI/Residual-v0", entry_point="agents.residual_v0:ResidualEnv",
         vector_entry_point="agents.decision_vector_env:residual_v0")
register(id="FTI/Residual-v1", entry_point="agents.residual_v1:ResidualV1Env",
         vector_entry_point="agents.decision_vector_env:residual_v1")
