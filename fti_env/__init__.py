"""fti_env: the Gymnasium package of the fti benchmark, a 7-DoF arm pressing on
walls of unknown stiffness and shape. Importing it (or ``gym.register_envs(fti_env)``)
registers the ids that need nothing above this package:

- ``FTI/ForceTracking-v0`` (:mod:`fti_env.force_tracking_v0`): the action sets the compliant offset x_dc;
  ``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`` steps N of them in one
  process (:mod:`fti_env.vector_env`).
- ``FTI/ForceTracking-v1`` (:mod:`fti_env.force_tracking_v1`): v0's task with a termination penalty
  that ending early never pays, an optional normalised observation and ``render_fps`` from dt.

``import fti`` registers every id, including those built over a control law
(``FTI/GainTuning-v0`` in :mod:`agents`).
"""

import warnings

from gymnasium.envs.registration import register

__version__ = "0.1.0"

register(id="FTI/ForceTracking-v0", entry_point="fti_env.force_tracking_v0:ForceTrackingEnv",
         vector_entry_point="fti_env.vector_env:ForceTrackingVectorEnv")
register(id="FTI/ForceTracking-v1", entry_point="fti_env.force_tracking_v1:ForceTrackingEnvV1",
         vector_entry_point="fti_env.vector_env:ForceTrackingVectorEnvV1")
# v0 is the benchmark's frozen scoring env, not superseded by v1 (another reward for training):
# silence Gymnasium's "out of date, consider upgrading" warning for it alone
warnings.filterwarnings("ignore", message=r".*FTI/ForceTracking-v0 is out of date", category=DeprecationWarning)
