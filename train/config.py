"""PPO training configuration: a JSON file in the repo (rl-zoo style) plus CLI overrides."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path

DEFAULT_CONFIG = Path(__file__).with_name("ppo.json")


@dataclass(frozen=True)
class TrainConfig:
    """Every knob of a training run; :func:`load_config` checks names and values.

    The defaults live in one place, ``train/ppo.json`` (the shipped agent's configuration):
    a config file only needs the keys it changes.
    """

    env_id: str
    env_kwargs: dict
    n_envs: int
    vec_env: str
    total_timesteps: int
    seed: int
    policy: str
    net_arch: tuple[int, ...]
    learning_rate: float
    learning_rate_schedule: str
    n_steps: int
    batch_size: int
    n_epochs: int
    gamma: float
    gae_lambda: float
    clip_range: float
    ent_coef: float
    vf_coef: float
    max_grad_norm: float
    normalize_observations: bool
    normalize_rewards: bool
    eval_freq: int
    eval_episodes: int
    eval_seed: int
    checkpoint_freq: int
    torch_threads: int


    def __post_init__(self) -> None:
        positive_ints = ("n_envs", "total_timesteps", "n_steps", "batch_size", "n_epochs", "eval_freq",
                         "eval_episodes", "checkpoint_freq", "torch_threads")
        for name in positive_ints:
            value = getattr(self, name)
            if not (isinstance(value, int) and not isinstance(value, bool) and value > 0):
                raise ValueError(f"config key {name!r} must be a positive integer, got {value!r}")
        for name in ("seed", "eval_seed"):
            value = getattr(self, name)
            if not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
                raise ValueError(f"config key {name!r} must be an integer >= 0, got {value!r}")
        unit_interval = ("gamma", "gae_lambda", "clip_range")
        for name in unit_interval:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0 < value <= 1):
                raise ValueError(f"config key {name!r} must be in (0, 1], got {value!r}")
        for name in ("learning_rate", "max_grad_norm", "vf_coef"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0):
                raise ValueError(f"config key {name!r} must be > 0, got {value!r}")
        if not (isinstance(self.ent_coef, (int, float)) and self.ent_coef >= 0):
            raise ValueError(f"config key 'ent_coef' must be >= 0, got {self.ent_coef!r}")
        for name in ("normalize_observations", "normalize_rewards"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"config key {name!r} must be true or false, got {getattr(self, name)!r}")
        arch = tuple(self.net_arch) if isinstance(self.net_arch, (list, tuple)) else None
        if not arch or not all(isinstance(n, int) and n > 0 for n in arch):
            raise ValueError(f"config key 'net_arch' must be a list of positive layer sizes, got {self.net_arch!r}")
        object.__setattr__(self, "net_arch", arch)
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"config key 'env_kwargs' must be an object, got {self.env_kwargs!r}")
        if self.vec_env not in ("native", "dummy"):
            raise ValueError(f"config key 'vec_env' must be 'native' or 'dummy', got {self.vec_env!r}")
        if self.learning_rate_schedule not in ("constant", "linear"):
            raise ValueError(f"config key 'learning_rate_schedule' must be 'constant' or 'linear', "
                             f"got {self.learning_rate_schedule!r}")
        if self.policy != "MlpPolicy":
            raise ValueError(f"config key 'policy' must be 'MlpPolicy', got {self.policy!r}")
        if (self.n_envs * self.n_steps) % self.batch_size != 0:
            raise ValueError(
                f"config key 'batch_size' ({self.batch_size}) must divide n_envs * n_steps "
                f"({self.n_envs} * {self.n_steps})"
            )

    def to_dict(self) -> dict:
        d = asdict(self)
        d["net_arch"] = list(self.net_arch)
        return d


def _read(path: Path) -> dict:
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"config file {str(path)!r} does not exist") from None
    except json.JSONDecodeError as err:
        raise ValueError(f"config file {str(path)!r} is not valid JSON: {err}") from None
    if not isinstance(data, dict):
        raise ValueError(f"config file {str(path)!r} must hold a JSON object, got {type(data).__name__}")
    known = {f.name for f in fields(TrainConfig)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValueError(f"unknown config key(s) {unknown} in {str(path)!r}; expected keys from {sorted(known)}")
    return data


def load_config(path: str | Path = DEFAULT_CONFIG, **overrides) -> TrainConfig:
    """The defaults of ``train/ppo.json``, then the keys of the JSON config at ``path``, then the
    non-None ``overrides``; validated. Unknown keys are errors."""
    data = _read(DEFAULT_CONFIG)
    data.update(_read(Path(path)))
    data.update({k: v for k, v in overrides.items() if v is not None})
    return TrainConfig(**data)
