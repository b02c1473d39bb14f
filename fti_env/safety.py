"""The benchmark's safety rule relative to the desired force, in one place.

A true contact force above ``SAFETY_FACTOR * f_d(t)`` is a *safety event*: the
harness counts its upward crossings (:mod:`fti.metrics`) and ``FTI/GainTuning-v0``
penalises the time spent above it. (The hard limit that ends an episode is the
scenario's absolute ``safety_force_n``, :mod:`fti_env.scenario`.)
"""

SAFETY_FACTOR = 1.5
