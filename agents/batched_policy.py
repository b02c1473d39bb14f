"""Learned policies in the batched evaluation: the episodes of one loaded policy as one object.

:func:`batched_policy` gives, for ``num_envs`` episodes of one
:class:`agents.policy_controller.PolicyController` (the controllers :meth:`PolicyController.fresh` makes
share its model, normaliser and schedule factory: :attr:`PolicyController.batch_key`), an object with
the row interface of a law (:class:`baselines.controller.Controller`): ``reset_rows(ids, dt_s, x_dc_scale_m)``,
``act_rows(ids, obs) -> float32 actions``, ``trace_rows(ids) -> {key: array}`` (the scalar ``trace()``'s keys).
Sub-env i gets what a ``PolicyController`` of its own gives, bit for bit
(``tests/test_batched_policy.py``):

- the schedule runs batched (:func:`agents.batched_schedules.for_schedule`: the scalar schedule's
  arithmetic elementwise; one scalar schedule per sub-env where a kind has no batched form);
- the sub-envs deciding on one control step (all, where the episodes started together) are normalised
  at once (``VecNormalize.normalize_obs``: elementwise, row by row the same numbers) and the policy then
  acts on each row alone (:class:`RowPredictor`): a torch forward over B rows need not give a row the
  bits of a one-row forward (the matrix product's kernel and blocking depend on the sizes; on this
  machine rows differ by up to 2e-7), and ``--backend pool`` runs ``model.predict`` on one row.
"""

from __future__ import annotations

import numpy as np

from agents.batched_schedules import for_schedule


def _plain_forward(policy):
    """The deterministic action of a one-row observation tensor through the policy's own layers, called as
    functions (what each module's ``forward`` calls: ``F.linear``, ``torch.tanh``, ``F.relu``), without
    building the action distribution: PPO's ``MlpPolicy`` (diagonal Gaussian, no gSDE: its mode is the mean)
    and SAC's (squashed Gaussian, or gSDE: the mode is ``tanh`` of the mean). None for any other policy (a
    flat Box observation and only Linear/Tanh/ReLU/Hardtanh layers are taken)."""
    import torch
    import torch.nn.functional as F
    from gymnasium import spaces
    from stable_baselines3.common.distributions import (DiagGaussianDistribution, SquashedDiagGaussianDistribution,
                                                        StateDependentNoiseDistribution, TanhBijector)
    from stable_baselines3.common.policies import ActorCriticPolicy
    from stable_baselines3.common.preprocessing import is_image_space
    from stable_baselines3.common.torch_layers import FlattenExtractor, MlpExtractor
    from stable_baselines3.sac.policies import Actor, SACPolicy
    from torch import nn

    space = policy.observation_space
    if not isinstance(space, spaces.Box) or is_image_space(space) or len(space.shape) != 1:
        return None
    if type(policy) is ActorCriticPolicy:
        if type(policy.action_dist) is not DiagGaussianDistribution or policy.use_sde \
                or type(policy.mlp_extractor) is not MlpExtractor:
            return None
        extractor, body, head, squash = (policy.pi_features_extractor, policy.mlp_extractor.policy_net,
                                         policy.action_net, False)
    elif type(policy) is SACPolicy and type(policy.actor) is Actor:
        actor = policy.actor
        dist = actor.action_dist
        if actor.use_sde:  # gSDE: the mode is the mean, through its bijector (tanh) where it squashes
            if type(dist) is not StateDependentNoiseDistribution or type(dist.bijector) not in (TanhBijector,
                                                                                                 type(None)):
                return None
            squash = dist.bijector is not None
        elif type(dist) is SquashedDiagGaussianDistribution:
            squash = True
        else:
            return None
        extractor, body, head = actor.features_extractor, actor.latent_pi, actor.mu
    else:
        return None
    if type(extractor) is not FlattenExtractor or (extractor.flatten.start_dim, extractor.flatten.end_dim) != (1, -1) \
            or type(body) is not nn.Sequential:
        return None  # (a Flatten(1, -1) of a (1, d) row is the row itself)
    steps = []
    for m in [*body, *(head if type(head) is nn.Sequential else [head])]:  # SAC's mu: Linear (+ Hardtanh clip)
        if type(m) is nn.Linear:
            steps.append((F.linear, (m.weight, m.bias)))
        elif type(m) is nn.Tanh:
            steps.append((torch.tanh, ()))
        elif type(m) is nn.ReLU and not m.inplace:
            steps.append((F.relu, ()))
        elif type(m) is nn.Hardtanh and not m.inplace:
            steps.append((F.hardtanh, (m.min_val, m.max_val)))
        else:
            return None
    if squash:
        steps.append((torch.tanh, ()))

    def forward(x):
        for fn, args in steps:
            x = fn(x, *args)
        return x

    return forward


class RowPredictor:
    """``model.predict(row, deterministic=True)`` for each row of a batch, one row at a time, the same numbers
    without SB3's per-call work: the training mode is set once (``predict`` sets it on every call, walking
    the modules), no checks or copies per row, one tensor, ``torch.no_grad`` and ``float()`` (elementwise) per
    batch, and for PPO's and SAC's MLP policies the layers' functions without the action distribution
    (:func:`_plain_forward`; else the policy's own ``_predict``) on each 1-row slice. The post-processing
    (``unscale_action`` of a squashed policy, else the clip to the action space) is elementwise and runs once
    over the rows."""

    def __init__(self, model, plain: bool = True):
        import torch
        from gymnasium import spaces

        policy = model.policy
        if not isinstance(policy.action_space, spaces.Box):
            raise TypeError(f"RowPredictor: a Box action space is needed, got {policy.action_space}")
        policy.set_training_mode(False)
        self.policy = policy
        self._torch = torch
        forward = _plain_forward(policy) if plain else None
        self.plain = forward is not None
        self._forward = forward if forward is not None else (lambda obs: policy._predict(obs, deterministic=True))
        self.shape = policy.action_space.shape

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Actions (rows, *action shape) of observation rows ``obs`` (each row as ``predict`` gets it)."""
        torch, forward, shape = self._torch, self._forward, self.shape
        if not len(obs):
            return np.empty((0, *shape), np.float32)
        with torch.no_grad():
            x = torch.as_tensor(obs)
            if self.plain:
                x = x.float()  # preprocess_obs of a Box observation
            actions = torch.cat([forward(row) for row in x.split(1)]).numpy().reshape((-1, *shape))
        p = self.policy
        if p.squash_output:
            return p.unscale_action(actions)
        return np.clip(actions, p.action_space.low, p.action_space.high)


class BatchedPolicy:
    """``num_envs`` episodes of one policy (see the module docstring); the call sequence of
    :meth:`PolicyController.act` per sub-env: reset -> (decide, n x (act, observe), features)."""

    def __init__(self, controller, num_envs: int):
        self.normalizer = controller.normalizer
        self.predict = RowPredictor(controller.model)
        self.schedule = for_schedule(num_envs, controller.schedule, controller.new_schedule)
        self.n = self.schedule.n
        self._k = np.zeros(num_envs, np.int64)
        self.dt_s, self.x_dc_scale_m = float("nan"), 0.2

    def reset_rows(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self._k[ids] = 0

    def _decide(self, ids: np.ndarray, feats: np.ndarray) -> None:
        if self.normalizer is not None:
            feats = self.normalizer.normalize_obs(feats)
        actions = np.asarray(self.predict(feats), dtype=np.float32)  # as PolicyController._decide hands it on
        self.schedule.decide(ids, actions.astype(np.float64))  # the batched schedules take float64 rows

    def act_rows(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        s = self.schedule
        k = self._k[ids]
        first = k == 0
        if first.any():
            j = ids[first]
            self._decide(j, s.reset(j, obs[first], self.dt_s, self.x_dc_scale_m))
        later = ~first
        if later.any():
            j = ids[later]
            s.observe(j, obs[later])
            due = k[later] % self.n == 0
            deciding = getattr(s, "deciding", None)  # a schedule may stop asking (Residual-v1 after its boost)
            if deciding is not None:
                due &= deciding[j]
            if due.any():
                jd = j[due]
                self._decide(jd, s.features(jd))
        self._k[ids] = k + 1
        return s.act(ids, obs)

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return self.schedule.trace(ids)


def batched_policy(controller, num_envs: int) -> BatchedPolicy:
    """The ``num_envs`` episodes of ``controller``'s policy as one object (reset it before the first act)."""
    return BatchedPolicy(controller, num_envs)
