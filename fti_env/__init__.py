"""fti_env: the Gymnasium package of the fti benchmark, a 7-DoF arm pressing on
walls of unknown stiffness and shape. Importing it (or ``gym.register_envs(fti_env)``)
registers the ids that need nothing above this package:

- ``FTI/ForceTracking-v0`` (:mod:`fti_env.force_tracking_v0`): the action sets the compliant offset x_dc;
  ``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")`` steps N of them in one
  process (:mod:`fti_env.vector_env`).
- ``FTI/ForceTracking-v1`` (:mod:`fti_env.force_tracking_v1`): v0's task with a termination penalty
  that ending early never pays and an optional normalised observation.
- ``FTI/SurfaceTracking-v0`` (:mod:`fti_env.surface_tracking_v0`): a force along the normal of a 3-D part whose
  true shape and pose are unknown, sliding against friction; the action is a 3-D compliant offset.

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
register(id="FTI/SurfaceTracking-v0", entry_point="fti_env.surface_tracking_v0:SurfaceTrackingEnv",
         vector_entry_point="fti_env.surface_tracking_v0:SurfaceTrackingVectorEnv")
# ForceTracking-v0 is the benchmark's frozen scoring env (fti eval, the leaderboard, the videos make it by
# id), not superseded by v1: v1 changes only the training reward, and the score reads no reward. Gymnasium's
# "out of date, consider upgrading to v1" is wrong advice for it, so it is silenced for this id alone; the
# older GainTuning-v0 and Residual-v0 keep the warning (their tests expect it), and the decision envs build
# their ForceTracking-v0 plant from its class, not through the id
warnings.filterwarnings("ignore", message=r".*FTI/ForceTracking-v0 is out of date", category=DeprecationWarning)
