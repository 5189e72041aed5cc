"""Training options: baselines HER's defaults, and the ranges every value must lie in.

The six parameters that the GA searches keep baselines' names (``polyak``, ``gamma``, ``q_lr``,
``pi_lr``, ``random_eps``, ``noise_eps``); any value in [0, 1] must be trainable.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

SEARCHED_PARAMS: tuple[str, ...] = ("polyak", "gamma", "q_lr", "pi_lr", "random_eps", "noise_eps")
"""The paper's six parameters, in the paper's chromosome order."""

ORIGINAL_PARAMS: dict[str, float] = {
    "polyak": 0.95,
    "gamma": 0.98,
    "q_lr": 0.001,
    "pi_lr": 0.001,
    "random_eps": 0.3,
    "noise_eps": 0.2,
}
"""baselines HER's values: the paper's 'original' column of Table 1."""


class ConfigError(ValueError):
    """A training option is outside its allowed range; the message names it."""


def _option(default: Any, help: str) -> Any:
    """A TrainConfig field with its one description: `gaher train --help` and the docs read it."""
    return field(default=default, metadata={"help": help})


@dataclass(frozen=True)
class TrainConfig:
    """One DDPG+HER training run. Defaults are baselines HER's (Plappert et al. 2018).

    Each field's ``metadata["help"]`` is its documentation, shown by ``gaher train --help``.
    """

    task: str = _option("FetchReach-v4", "task of gaher.tasks.TASKS")
    seed: int = _option(0, "seed of every random choice of the run (envs, exploration, replay, init), >= 0")
    workers: int = _option(1, "baselines MPI workers reproduced in one process: W x rollout_batch_size episodes "
                              "per cycle, each update on W x batch_size samples (the paper: 4), >= 1")
    epochs: int = _option(50, "epochs at most, >= 1")
    stop_at: float = _option(0.85, "success threshold: epochs_to_threshold is the first epoch whose test "
                                   "success is >= stop_at, [0, 1]")
    stop: bool = _option(True, "end training at that epoch (the paper's fitness needs no more); "
                               "`gaher train --no-stop` trains every epoch")
    polyak: float = _option(ORIGINAL_PARAMS["polyak"],
                            "target <- polyak * target + (1 - polyak) * main, once per cycle, [0, 1]")
    gamma: float = _option(ORIGINAL_PARAMS["gamma"], "discount factor, [0, 1]")
    q_lr: float = _option(ORIGINAL_PARAMS["q_lr"], "critic learning rate, [0, 1]")
    pi_lr: float = _option(ORIGINAL_PARAMS["pi_lr"], "actor learning rate, [0, 1]")
    random_eps: float = _option(ORIGINAL_PARAMS["random_eps"], "probability of a uniformly random action, [0, 1]")
    noise_eps: float = _option(ORIGINAL_PARAMS["noise_eps"],
                               "std of the Gaussian action noise, as a fraction of max_u, [0, 1]")
    n_cycles: int | None = _option(None, "cycles per epoch; default: the task's baselines value (FetchReach 10, "
                                         "else 50), >= 1")
    n_batches: int = _option(40, "gradient updates per cycle, >= 1")
    batch_size: int = _option(256, "transitions per update and worker, >= 1")
    rollout_batch_size: int = _option(2, "episodes per cycle and worker, >= 1")
    n_test_rollouts: int = _option(10, "deterministic test episodes per epoch, per worker and rollout, >= 1")
    replay_k: int = _option(4, "HER future relabelling ratio: a goal is relabelled with probability "
                               "1 - 1/(1+k), >= 0 (0: no HER)")
    hidden: tuple[int, ...] = _option((256, 256, 256), "hidden layer sizes of actor and critic, each >= 1")
    buffer_size: int = _option(1_000_000, "replay buffer size in transitions, per worker, >= 1")
    action_l2: float = _option(1.0, "weight of the actor's action penalty mean((pi / max_u)^2), >= 0")
    clip_obs: float = _option(200.0, "observations and goals clipped to [-clip_obs, clip_obs] before "
                                     "normalising, >= 0")
    norm_eps: float = _option(0.01, "floor of the normaliser's std, >= 0")
    norm_clip: float = _option(5.0, "normalised inputs clipped to [-norm_clip, norm_clip], >= 0")
    test_every_cycles: int | None = _option(None, "also test every this many cycles (fine_tests.csv, "
                                                  "run.json fine_env_steps_to_threshold), on test envs of their own "
                                                  "so that the epoch tests stay as they are; >= 1, default: off")
    precision: str = _option("fp32", "matrix products of the wide hidden layers in fp32 (baselines) or bf16 "
                                     "(faster on CPUs with AMX/AVX512-BF16; a numerical deviation)")
    threads: int = _option(1, "torch threads (execution only, not part of the algorithm), >= 1")

    def __post_init__(self) -> None:
        for name in SEARCHED_PARAMS:
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or math.isnan(value) or not 0.0 <= value <= 1.0:
                raise ConfigError(f"{name} = {value!r} is outside the allowed range [0, 1]")
        positive_ints = ("workers", "epochs", "n_batches", "batch_size", "rollout_batch_size",
                         "n_test_rollouts", "buffer_size", "threads")
        for name in positive_ints:
            value = getattr(self, name)
            if not isinstance(value, int) or value < 1:
                raise ConfigError(f"{name} = {value!r} must be an integer >= 1")
        for name in ("n_cycles", "test_every_cycles"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or isinstance(value, bool) or value < 1):
                raise ConfigError(f"{name} = {value!r} must be an integer >= 1 (or left out)")
        if not isinstance(self.replay_k, int) or self.replay_k < 0:
            raise ConfigError(f"replay_k = {self.replay_k!r} must be an integer >= 0")
        if self.precision not in ("fp32", "bf16"):
            raise ConfigError(f"precision = {self.precision!r} must be 'fp32' or 'bf16'")
        if not isinstance(self.stop_at, (int, float)) or not 0.0 <= self.stop_at <= 1.0:
            raise ConfigError(f"stop_at = {self.stop_at!r} is outside the allowed range [0, 1]")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed = {self.seed!r} must be an integer >= 0")
        if not self.hidden or any(not isinstance(h, int) or h < 1 for h in self.hidden):
            raise ConfigError(f"hidden = {self.hidden!r} must be a non-empty list of integers >= 1")
        for name in ("action_l2", "clip_obs", "norm_eps", "norm_clip"):
            if getattr(self, name) < 0:
                raise ConfigError(f"{name} = {getattr(self, name)!r} must be >= 0")
        from gaher.tasks import get_task

        try:
            get_task(self.task)
        except ValueError as err:
            raise ConfigError(f"task: {err}") from None

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> TrainConfig:
        """Build from a mapping (a GA individual, a workflow job); unknown keys are an error."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ConfigError(f"unknown training option(s): {', '.join(unknown)}")
        values = dict(values)
        if "hidden" in values:
            values["hidden"] = tuple(values["hidden"])
        return cls(**values)

    def to_dict(self) -> dict[str, Any]:
        """The fields as JSON values; an option that is off (test_every_cycles None) is left out, so
        that the records of runs without it stay as they were before the option existed."""
        record = dataclasses.asdict(self)
        record["hidden"] = list(self.hidden)
        if self.test_every_cycles is None:
            del record["test_every_cycles"]
        return record

    @property
    def cycles_per_epoch(self) -> int:
        from gaher.tasks import get_task

        return self.n_cycles if self.n_cycles is not None else get_task(self.task).n_cycles


def train_argv(settings: dict[str, Any]) -> list[str]:
    """The `gaher train` options for a mapping of TrainConfig fields, the inverse of gaher.cli.parse_train_args
    (None: the trainer's default, left out; stop False: --no-stop)."""
    argv: list[str] = []
    for name, value in settings.items():
        if name == "stop":
            argv += [] if value else ["--no-stop"]
        elif value is not None:
            argv += [f"--{name.replace('_', '-')}", *(map(str, value) if isinstance(value, list) else [str(value)])]
    return argv
