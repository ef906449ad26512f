"""The team's shape and the paper's names: robots, particles and the atoms about them.

Robots are ``A1`` .. ``AN``; behaviours 1 .. Nb are ordered by likelihood (the paper's default:
speeds 2, 1 and 0.5 m/s). Robot i's particle of robot j under behaviour b, the paper's p_ij,b, is
``pij_b`` up to nine robots and ``pi_j_b`` from ten on (``p1_12_2``), so that ``p1_12_2`` (robot
1's particle of robot 12) and ``p11_2_2`` (robot 11's of robot 2) stay apart.

The atoms (built with del_core's syntax classes, never as strings):

- ``track(Aj, pij_b)``: robot j tracks its b-th particle. Every robot propagates its own copy of
  each particle from the same shared data, so all copies stand for one state: a world makes
  ``track(Aj, p1j_b)``, ..., ``track(Aj, pNj_b)`` all true or all false, and each robot writes
  its formulas with its own copy's name, as the paper does (``B_A1 B_A2 track(A1, p21_1)``).
- ``anchor(Ai, pi1_b, ..., piN_b)``: robot i's common belief set C_i is its b-th particles of
  every robot. This is the paper's ``anchor(A_i, p_ii,b, p_ij,b)`` with one particle per robot
  (the paper states it for two). Exactly one anchor atom of each robot holds in every world.
- ``pij_b @ pji_b``: the b-th particles of robots i and j meet (the paper's a_0);
  ``Ai @ pij_b``: robot i is within range of where its particle of j is; ``Ai @ Aj``: robots i
  and j are connected. These observability atoms describe the meeting that has just happened
  and are cleared when the anchor advances.

>>> shape = TeamShape(3)
>>> shape.particle(1, 3, 2), TeamShape(12).particle(1, 12, 2)
('p13_2', 'p1_12_2')
>>> str(shape.track(3, 2)), str(shape.track(3, 2, owner=1))
('track(A3, p33_2)', 'track(A3, p13_2)')
>>> str(shape.anchor(2, 1))
'anchor(A2, p21_1, p22_1, p23_1)'
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from itertools import combinations

from del_core import And, Formula, Observes, Predicate
from epiplan.errors import EpiplanError

__all__ = ["TeamShape", "PAPER_SPEEDS", "LONG_NAMES_FROM"]

#: The paper's behaviours: particles travelling at 2, 1 and 0.5 m/s ("Simulations").
PAPER_SPEEDS: tuple[float, ...] = (2.0, 1.0, 0.5)

#: From this many robots on, particle names separate their indices with underscores.
LONG_NAMES_FROM = 10


def _is_integer(value: object) -> bool:
    """Whether ``value`` is an integer and not a bool."""
    return isinstance(value, int) and not isinstance(value, bool)


@dataclass(frozen=True)
class TeamShape:
    """How many robots and behaviours the team has: everything the names and event models
    depend on. Robots and behaviours are numbered from 1."""

    n_robots: int
    n_behaviours: int = len(PAPER_SPEEDS)

    def __post_init__(self) -> None:
        if not _is_integer(self.n_robots) or self.n_robots < 2:
            raise EpiplanError(f"a team has at least 2 robots, not {self.n_robots!r}")
        if not _is_integer(self.n_behaviours) or self.n_behaviours < 2:
            raise EpiplanError(f"a team needs at least 2 behaviours per robot, not "
                               f"{self.n_behaviours!r}")

    @property
    def robots(self) -> range:
        """The robot indices 1 .. N."""
        return range(1, self.n_robots + 1)

    @property
    def behaviours(self) -> range:
        """The behaviour indices 1 .. Nb, most likely first."""
        return range(1, self.n_behaviours + 1)

    @cached_property
    def agents(self) -> tuple[str, ...]:
        """The agent names ``A1`` .. ``AN``."""
        return tuple(self.robot(i) for i in self.robots)

    def check_robot(self, index: object, role: str = "robot") -> int:
        """``index`` if it names a robot of the team, else an ``EpiplanError`` naming it."""
        if not (_is_integer(index) and 1 <= index <= self.n_robots):
            raise EpiplanError(f"{role}: no robot {index!r} in a team of {self.n_robots} "
                               f"(robots are numbered 1 to {self.n_robots})")
        return index

    def check_behaviour(self, index: object, role: str = "behaviour") -> int:
        """``index`` if it names a behaviour, else an ``EpiplanError`` naming it."""
        if not (_is_integer(index) and 1 <= index <= self.n_behaviours):
            raise EpiplanError(f"{role}: no behaviour {index!r} (behaviours are numbered 1 to "
                               f"{self.n_behaviours})")
        return index

    @staticmethod
    def robot(index: int) -> str:
        """The agent name of robot ``index``: ``A1``, ``A2``, ..."""
        return f"A{index}"

    def particle(self, owner: int, about: int, behaviour: int) -> str:
        """Robot ``owner``'s particle of robot ``about`` under ``behaviour``: p_{owner about,b}."""
        if self.n_robots >= LONG_NAMES_FROM:
            return f"p{owner}_{about}_{behaviour}"
        return f"p{owner}{about}_{behaviour}"

    def track(self, tracker: int, behaviour: int, *, owner: int | None = None) -> Predicate:
        """``track(A{tracker}, p{owner}{tracker}_{behaviour})``, in robot ``owner``'s copy (the
        tracker's own by default)."""
        copy = tracker if owner is None else owner
        return Predicate("track", (self.robot(tracker), self.particle(copy, tracker, behaviour)))

    def track_keys(self, tracker: int, behaviour: int) -> tuple[str, ...]:
        """The valuation keys of every copy of ``track(A{tracker}, p?{tracker}_{behaviour})``."""
        return tuple(self.track(tracker, behaviour, owner=o).key for o in self.robots)

    def anchor(self, owner: int, behaviour: int) -> Predicate:
        """``anchor(A{owner}, p{owner}1_b, ..., p{owner}N_b)``: robot ``owner``'s common belief
        set is its ``behaviour``-th particles."""
        return Predicate("anchor", (self.robot(owner), *self.common_belief_set(owner, behaviour)))

    def common_belief_set(self, owner: int, behaviour: int) -> tuple[str, ...]:
        """C_i for anchor index b: robot ``owner``'s b-th particle of every robot, by name."""
        return tuple(self.particle(owner, j, behaviour) for j in self.robots)

    def anchored_on(self, behaviour: int) -> Formula:
        """Every robot anchors on its ``behaviour``-th particles: the consensus C_i ≡ C_j."""
        return And(tuple(self.anchor(i, behaviour) for i in self.robots))

    def particles_meet(self, first: int, second: int, behaviour: int) -> Observes:
        """``p{first}{second}_b @ p{second}{first}_b``: the two robots' b-th particles meet."""
        return Observes(self.particle(first, second, behaviour),
                        self.particle(second, first, behaviour))

    def in_range_of_particle(self, robot: int, about: int, behaviour: int) -> Observes:
        """``A{robot} @ p{robot}{about}_b``: the robot is in range of its particle of ``about``."""
        return Observes(self.robot(robot), self.particle(robot, about, behaviour))

    def connected(self, first: int, second: int) -> Observes:
        """``A{first} @ A{second}``: the two robots are within communication range."""
        return Observes(self.robot(first), self.robot(second))

    def pairs(self) -> list[tuple[int, int]]:
        """Every pair of robots (i, j) with i < j."""
        return list(combinations(self.robots, 2))

    @cached_property
    def observation_keys(self) -> tuple[str, ...]:
        """The valuation keys of every observability atom a meeting can set."""
        keys = [self.connected(i, j).key for i, j in self.pairs()]
        for b in self.behaviours:
            keys += [self.particles_meet(i, j, b).key for i, j in self.pairs()]
            keys += [self.in_range_of_particle(i, j, b).key
                     for i in self.robots for j in self.robots if i != j]
        return tuple(keys)

    @cached_property
    def initial_atoms(self) -> tuple[str, ...]:
        """The atoms true at the start: everyone tracks and anchors on its first particles."""
        keys = [key for j in self.robots for key in self.track_keys(j, 1)]
        return tuple(keys + [self.anchor(i, 1).key for i in self.robots])
