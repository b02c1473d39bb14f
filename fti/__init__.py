"""fti: the harness of the force-tracking benchmark, on top of ``agents``,
``baselines`` and ``fti_env``: the CLI (:mod:`fti.cli`), evaluation, score,
suites, leaderboard, plots, demo, video, bench, plant checks, gain tuning,
pretrained selection and the studies (:mod:`fti.studies`).

``import fti`` (or ``gym.register_envs(fti)``) registers every env id.
"""

import agents  # noqa: F401  (registers FTI/GainTuning-v0)
import fti_env  # noqa: F401  (registers FTI/ForceTracking-v0)

__version__ = "0.1.0"
