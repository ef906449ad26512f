"""The grid of a sweep: maps x methods x failure scenarios x team sizes x communication ranges.

Seeds come from one root seed: map k's seed is drawn from ``SeedSequence(root, spawn_key=(k,))``,
so a sweep is the same anywhere, and a mission's scenario is ``mission_scenario(seed, robots,
failures)``: a function of (root seed, map index, robots, failures) only, never of the method,
so methods are paired on the same map and the same failures. Each :class:`Mission` of the grid
can be run alone again with ``epiplan simulate`` (:meth:`Mission.simulate_command`).

>>> sweep = Sweep(maps=2, seed=0, methods=("epistemic", "ideal"), failures=(1,))
>>> [(m.map, m.method) for m in sweep.missions()]
[(0, 'epistemic'), (0, 'ideal'), (1, 'epistemic'), (1, 'ideal')]
>>> sweep.missions()[0].seed == sweep.missions()[1].seed
True
"""

from __future__ import annotations

import shlex
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from epiplan.config import METHODS, TeamConfig
from epiplan.errors import EpiplanError

__all__ = ["Mission", "Sweep", "SweepError", "map_seed", "row_key"]


class SweepError(EpiplanError):
    """A sweep is malformed, or its output folder holds another sweep; the message says which."""


def map_seed(root: int, index: int) -> int:
    """The seed of map ``index`` of the sweep with root seed ``root`` (a 32-bit number).

    >>> map_seed(0, 0) == map_seed(0, 0) != map_seed(0, 1)
    True
    """
    sequence = np.random.SeedSequence(root, spawn_key=(index,))
    return int(sequence.generate_state(1, dtype=np.uint32)[0])


def row_key(row: Any) -> tuple[int, str, int, int, float]:
    """A ``results.csv`` row's mission key (:attr:`Mission.key`), which ``coverage.jsonl``
    keys its curves by."""
    return (int(row["map"]), str(row["method"]), int(row["failures"]), int(row["robots"]),
            float(row["comm_range"]))


@dataclass(frozen=True)
class Mission:
    """One mission of a sweep: the row key of ``results.csv`` and what ``simulate`` needs."""

    map: int
    seed: int
    method: str
    failures: int
    robots: int
    comm_range: float

    @property
    def key(self) -> tuple[int, str, int, int, float]:
        """What identifies the mission within its sweep."""
        return self.map, self.method, self.failures, self.robots, self.comm_range

    def simulate_command(self, config_path: str | None = None) -> str:
        """The ``epiplan simulate`` command line that runs this mission alone."""
        words = ["epiplan", "simulate", "--seed", str(self.seed), "--method", self.method,
                 "--failures", str(self.failures), "--robots", str(self.robots),
                 "--comm-range", f"{self.comm_range:g}"]
        if config_path:
            words += ["--config", config_path]
        return shlex.join(words)


@dataclass(frozen=True)
class Sweep:
    """What a sweep runs (the defaults of ``epiplan sweep``: the paper's experiment).

    ``config`` holds every other constant; ``map_settings`` (a ``MapSettings`` field mapping, as
    the configuration file's ``[map]`` table gives it) draws the maps; ``config_path`` is the
    file they came from, named in the ``simulate`` command of each row."""

    maps: int = 15
    seed: int = 0
    methods: tuple[str, ...] = METHODS
    failures: tuple[int, ...] = (0, 1, 2)
    robots: tuple[int, ...] = (2,)
    comm_ranges: tuple[float, ...] = (10.0,)
    config: TeamConfig = field(default_factory=TeamConfig)
    map_settings: tuple[tuple[str, Any], ...] = ()
    config_path: str | None = None

    def __post_init__(self) -> None:
        if self.maps < 1:
            raise SweepError(f"maps: at least 1, not {self.maps}")
        for name in ("methods", "failures", "robots", "comm_ranges"):
            values = getattr(self, name)
            if not values or len(set(values)) != len(values):
                raise SweepError(f"{name}: one or more distinct values, not {list(values)}")
        unknown = [m for m in self.methods if m not in METHODS]
        if unknown:
            raise SweepError(f"methods: {', '.join(unknown)} unknown (known: {', '.join(METHODS)})")
        if min(self.robots) < 1 or min(self.failures) < 0:
            raise SweepError("robots: at least 1 each; failures: at least 0 each")
        if max(self.failures) > min(self.robots):
            raise SweepError(f"failures: {max(self.failures)} robots cannot fail in a team of "
                             f"{min(self.robots)}")
        if min(self.comm_ranges) <= 0:
            raise SweepError(f"comm_range: positive distances, not {list(self.comm_ranges)}")

    def missions(self) -> list[Mission]:
        """Every mission, grouped so that the methods of one map and scenario are adjacent."""
        return [Mission(k, map_seed(self.seed, k), method, failures, robots, float(comm_range))
                for robots in self.robots for comm_range in self.comm_ranges
                for failures in self.failures for k in range(self.maps)
                for method in self.methods]

    def describe(self) -> dict[str, Any]:
        """The sweep as plain values, stored beside its results so ``--resume`` can tell that
        an output folder holds this sweep."""
        values = asdict(self)
        values["config"] = self.config.to_dict()
        values["map_settings"] = dict(self.map_settings)
        values["methods"], values["failures"] = list(self.methods), list(self.failures)
        values["robots"], values["comm_ranges"] = list(self.robots), list(self.comm_ranges)
        values.pop("config_path")
        return values
