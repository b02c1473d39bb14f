"""A trained policy as a controller, interchangeable with the baselines (``policy:<spec>`` in ``fti eval``).

``load_policy_controller(spec)`` takes

- ``ppo`` or ``sac``: the shipped ``agents/pretrained/<algo>/`` (``model.zip``,
  ``vecnormalize.pkl``, ``config.yml``);
- ``<method>/seed<k>``: one shipped training run, ``agents/trained/<method>/seed<k>/``
  (:func:`trained_methods` lists the methods; ``fti eval --methods <method>`` runs all its seeds);
- a run directory of ``fti train`` (``model.zip``, ``vecnormalize.pkl``, ``config.yml``),
  or a policy ``.zip`` with those files beside it;
- an RL Zoo log directory (``logs/<algo>/<env>_<n>/``: ``<env>.zip`` and
  ``<env>/{config.yml, args.yml, vecnormalize.pkl}``), final model.

Shipped names come first, as installed with the package (a wheel carries them): a folder of
the same name in the working directory is given as a path, ``./ppo``.

Loading a model needs the ``rl`` extra (torch, stable-baselines3: :mod:`agents.extras`); nothing
here imports them before a model is loaded.

A model trained with VecNormalize needs its statistics (about 5 points lost without
them): where they are missing the load is refused unless ``normalize=False``
(``fti eval --no-normalize``), or the run's record says it trained unnormalised.

Every learned method is a decision loop over a *schedule* (the object its training
env runs, so evaluation acts on exactly what training saw): ``reset(obs, dt_s,
x_dc_scale_m) -> features``, ``decide(action)``, per control step ``act(obs)`` and
``observe(obs)``, and ``features()`` every ``n`` control steps. :data:`SCHEDULES`
maps each env id to the schedule it trains with.
"""

from __future__ import annotations

import pickle
import zipfile
from pathlib import Path

import numpy as np
import yaml

from fti_env.config_files import read_yaml
from fti_env.validation import ConfigError

PRETRAINED_DIR = Path(__file__).resolve().parent / "pretrained"
TRAINED_DIR = Path(__file__).resolve().parent / "trained"  # every trained method's runs, <method>/seed<k>/
ALGOS = ("ppo", "sac")


def _gain_v0(env_kwargs: dict):
    from agents.gain_schedule import GainScheduler

    return GainScheduler(int(env_kwargs.get("control_steps_per_decision", 10)))


def _gain_v1(env_kwargs: dict):
    from agents.gain_tuning_v1 import schedule_from_kwargs

    return schedule_from_kwargs(env_kwargs)


def _residual(env_kwargs: dict):
    from agents.residual_v0 import schedule_from_kwargs

    return schedule_from_kwargs(env_kwargs)


def _direct(env_kwargs: dict):
    from agents.direct import schedule_from_kwargs

    return schedule_from_kwargs(env_kwargs)


def _residual_v1(env_kwargs: dict):
    from agents.residual_v1 import schedule_from_kwargs

    return schedule_from_kwargs(env_kwargs)


SCHEDULES = {"FTI/GainTuning-v0": _gain_v0, "FTI/GainTuning-v1": _gain_v1, "FTI/Residual-v0": _residual,
             "FTI/Residual-v1": _residual_v1, "FTI/ForceTracking-v1": _direct}


class PolicyController:
    """A policy (anything with SB3's ``predict``) driving a schedule, at the control rate."""

    name = "policy"

    def __init__(self, model, obs_normalizer, schedule, label: str, make_schedule=None):
        self.model = model
        self.normalizer = obs_normalizer
        self.schedule = schedule
        self.n = schedule.n
        self.label = label
        self._make_schedule = make_schedule

    def new_schedule(self):
        """An unused schedule of this policy's kind and parameters (for another episode)."""
        import copy

        return self._make_schedule() if self._make_schedule is not None else copy.deepcopy(self.schedule)

    def fresh(self) -> "PolicyController":
        """A new controller of the same policy for another episode: the loaded model and normaliser shared
        (``predict`` is deterministic and reads only), a schedule of its own."""
        return PolicyController(self.model, self.normalizer, self.new_schedule(), self.label, self._make_schedule)

    @property
    def batch_key(self) -> tuple:
        """What the controllers of one policy share (``fresh()`` keeps it): the loaded model, its normaliser and
        schedule factory (the batched evaluation runs the episodes of one key as one object,
        :mod:`agents.batched_policy`)."""
        return id(self.model), id(self.normalizer), id(self._make_schedule) if self._make_schedule else id(self)

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        self._dt_s, self._x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self._k = 0

    def _decide(self, feats: np.ndarray) -> None:
        if self.normalizer is not None:
            feats = self.normalizer.normalize_obs(feats)
        action, _ = self.model.predict(feats, deterministic=True)
        self.schedule.decide(np.asarray(action, dtype=np.float32).reshape(-1))

    def act(self, obs: np.ndarray) -> np.ndarray:
        # the same call sequence as the training env: reset -> (decide, n x (act, observe), features)
        if self._k == 0:
            self._decide(self.schedule.reset(obs, self._dt_s, self._x_dc_scale_m))
        else:
            self.schedule.observe(obs)
            # a schedule may stop asking for decisions (``deciding`` False: Residual-v1 after its boost)
            if self._k % self.n == 0 and getattr(self.schedule, "deciding", True):
                self._decide(self.schedule.features())
        self._k += 1
        return self.schedule.act(obs)

    def trace(self) -> dict[str, float]:
        return self.schedule.trace()


def controller_for_model(env_id: str, model, obs_normalizer, env_kwargs: dict, label: str) -> PolicyController:
    """The controller of a model trained on ``env_id`` with ``env_kwargs``."""
    if env_id not in SCHEDULES:
        raise ConfigError(f"policy: env id {env_id!r} is not one of {sorted(SCHEDULES)}")
    def make_schedule():
        return SCHEDULES[env_id](env_kwargs)

    schedule = make_schedule()
    obs_shape, act_shape = schedule.observation_shape, schedule.action_shape
    if model.observation_space.shape != obs_shape or model.action_space.shape != act_shape:
        raise ConfigError(f"policy: {label}: the model was trained for observations {model.observation_space.shape}"
                          f" and actions {model.action_space.shape}; {env_id} needs {obs_shape} and {act_shape}")
    return PolicyController(model, obs_normalizer, schedule, label, make_schedule)


class _ZooLoader(yaml.SafeLoader):
    """Safe YAML that reads RL Zoo's ``!!python/object/apply:collections.OrderedDict`` as a plain mapping."""


_ZooLoader.add_constructor(
    "tag:yaml.org,2002:python/object/apply:collections.OrderedDict",
    lambda loader, node: {k: v for k, v in loader.construct_sequence(node.value[0], deep=True)}
    if isinstance(node, yaml.SequenceNode) else {})


def _read_zoo_yaml(path: Path) -> dict:
    """An RL Zoo ``args.yml`` / ``config.yml`` (RL Zoo dumps OrderedDicts, which strict YAML refuses)."""
    try:
        data = yaml.load(path.read_text(), Loader=_ZooLoader) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"policy: {path}: malformed YAML ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"policy: {path}: expected a mapping")
    return data


def _zoo_dir(folder: Path) -> tuple[Path, Path, dict] | None:
    """(model, vecnormalize path, record) of an RL Zoo log directory, or None if it is not one."""
    for sub in sorted(p for p in folder.iterdir() if p.is_dir() and (p / "args.yml").is_file()):
        args = _read_zoo_yaml(sub / "args.yml")
        hyper = _read_zoo_yaml(sub / "config.yml") if (sub / "config.yml").is_file() else {}
        model = folder / f"{sub.name}.zip"
        record = {"algo": args.get("algo"), "env_id": args.get("env"), "env_kwargs": hyper.get("env_kwargs") or {},
                  "normalize": hyper.get("normalize", False)}
        if args.get("env_kwargs"):  # the command line overrides the config, as in RL Zoo
            record["env_kwargs"] = {**record["env_kwargs"], **args["env_kwargs"]}
        return model, sub / "vecnormalize.pkl", record
    return None


def trained_methods() -> list[str]:
    """The names of the shipped trained methods: each folder of :data:`TRAINED_DIR` with a ``seed<k>/model.zip``."""
    if not TRAINED_DIR.is_dir():
        return []
    return sorted(p.name for p in TRAINED_DIR.iterdir() if p.is_dir() and any(p.glob("seed*/model.zip")))


def shipped_policy(spec: str) -> Path | None:
    """The shipped run a name stands for: ``ppo``/``sac`` (pretrained) or ``<method>/seed<k>`` (trained); else None."""
    if spec in ALGOS:
        return PRETRAINED_DIR / spec
    method, _, run = spec.partition("/")
    if method in trained_methods() and run.startswith("seed") and run[4:].isdigit():
        return TRAINED_DIR / method / run
    return None


def policy_files(spec: str) -> tuple[Path, Path, dict | None]:
    """(model, vecnormalize path, run record or None) for a shipped name, a run or Zoo directory, or a .zip."""
    path = shipped_policy(spec) or Path(spec)
    if path.is_dir():
        zoo = _zoo_dir(path)
        if zoo is not None:
            return zoo
        model = path / "model.zip"
    else:
        model, path = path, path.parent
    cfg = path / "config.yml"
    record = read_yaml(cfg) if cfg.is_file() else None  # fti's own run record: strict YAML
    if record is not None and not isinstance(record, dict):
        raise ConfigError(f"policy: {cfg}: expected a mapping (the run record fti train writes)")
    if record is not None and spec in ALGOS:
        record.setdefault("algo", spec)
    return model, path / "vecnormalize.pkl", record


def method_runs(folder: str | Path) -> list[Path]:
    """The training runs of a method: a shipped method's name (:func:`trained_methods`: its runs in
    ``agents/trained/<method>/``) or a folder of ``seed<k>/`` run directories (as ``fti train`` writes them,
    ``runs/<algo>/seed<k>``), by k; at least two, each with its model."""
    shipped = trained_methods()
    path = TRAINED_DIR / str(folder) if str(folder) in shipped else Path(folder)
    if not path.is_dir():
        raise ConfigError(f"--methods: {str(folder)!r} is neither a shipped method ({', '.join(shipped)}) nor a "
                          "folder; give a method's name or its folder of training runs seed<k>/")
    runs = sorted((p for p in path.iterdir() if p.is_dir() and p.name.startswith("seed") and p.name[4:].isdigit()),
                  key=lambda p: int(p.name[4:]))
    if len(runs) < 2:
        raise ConfigError(f"--methods: {str(folder)!r} holds {len(runs)} training run folders seed<k>/; a method is "
                          "two or more (one run is a policy: give it as policy:<run dir>)")
    missing = [str(r) for r in runs if not (r / "model.zip").is_file()]
    if missing:
        raise ConfigError(f"--methods: {missing} hold no model.zip (not fti train run directories)")
    return runs


def load_policy_controller(spec: str, normalize: bool = True) -> PolicyController:
    """A controller from ``ppo``/``sac``, a run or RL Zoo directory, or a policy .zip; clear errors otherwise.

    ``normalize=False`` runs a model without VecNormalize statistics (refused otherwise when they are missing).
    """
    from agents.extras import require_rl

    require_rl(f"policy:{spec}")
    from stable_baselines3 import PPO, SAC

    model_path, norm_path, record = policy_files(spec)
    if not model_path.is_file():
        raise ConfigError(f"policy: {str(model_path)!r} does not exist; give 'ppo', 'sac', a shipped run "
                          "'<method>/seed<k>', a run or RL Zoo log directory, or a policy .zip")
    record = record or {}
    algo = str(record.get("algo", "ppo")).lower()
    if algo not in ALGOS:
        raise ConfigError(f"policy: {spec}: algo {algo!r} is not one of {list(ALGOS)}")
    if not zipfile.is_zipfile(model_path):
        raise ConfigError(f"policy: {model_path} is not a stable-baselines3 policy file (not a zip archive)")
    try:
        model = {"ppo": PPO, "sac": SAC}[algo].load(model_path, device="cpu")
    except Exception as exc:  # SB3 raises many kinds on a corrupt archive
        raise ConfigError(f"policy: {model_path} could not be loaded as a {algo.upper()} policy "
                          f"({type(exc).__name__}: {exc})") from None
    env_id = str(record.get("env_id", "FTI/GainTuning-v0"))
    normalizer = None
    if normalize and norm_path.is_file():
        try:
            with open(norm_path, "rb") as fh:
                normalizer = pickle.load(fh)
            normalizer.normalize_obs(np.zeros(model.observation_space.shape, dtype=np.float32))
        except Exception as exc:
            raise ConfigError(f"policy: {norm_path} is not a VecNormalize file ({type(exc).__name__}: {exc})") from None
    elif normalize and record.get("normalize", True) is not False:
        raise ConfigError(f"policy: {spec}: no VecNormalize statistics ({norm_path} is missing) and "
                          f"{'its record does not say' if record else 'no run record says'} it trained without "
                          "them; a normalised policy runs badly on raw features: put vecnormalize.pkl beside the "
                          "model, or pass --no-normalize to run it unnormalised on purpose")
    return controller_for_model(env_id, model, normalizer, dict(record.get("env_kwargs") or {}),
                                label=f"policy:{spec}")
