"""The particles P_i: every robot j under every behaviour b, propagated from shared data only.

Particle p_ij,b is where robot i predicts robot j to be if j behaves as b (b = 1 the nominal
speed, b > 1 the speeds after failures). Every robot propagates every particle, for the whole
team, from the same inputs: the last whole-team :class:`~epiplan.planner.contact.Contact` (its
merged map, its commonly known obstacles, t_r measured from it), the anchor (common knowledge),
and the predicted coverage of the common-belief particles, which mark the cells within lidar range
as seen as they move (no obstacle is revealed to a particle). So the particles of every robot
agree to the last bit: that is the consensus the paper relies on.

Each step moves each particle a step of kappa v_b along the weighted sum of unit directions
(eq:taskTotalForce as the authors' code writes it: every term is normalised before its weight):

- F1, toward its share of the frontier (a GAP, eq:gapProb, solved every ``assignment_period``
  steps and held between, less the cells that stopped being frontier). With ``frontier_pull =
  "geodesic"`` (the default) the pull follows the grid path length to the nearest cell of the
  share over the contact's map, a navigation function without the local minima that the
  straight inverse-square pull of eq:gotofront (``"straight"``) has behind obstacles; a particle
  whose cell is off that field (inside a known obstacle's clearance) falls back on the straight
  pull. The paper's reading
  (``gap_reading = "paper"``): for p_ij,b the columns are robot j at p_ij,b with speed v_b and
  every other robot k at its common-belief particle p_ik,a (a the anchor). The per-behaviour
  reading (``"behaviour"``) solves one GAP per behaviour over the particles p_ik,b of every k;
  the two agree for the anchor behaviour.
- F2, the teammates (the common belief set C_i, eq:cooperativeBehavior): repulsion with weight
  1 before tau; after it the authors' ramp, the weight growing as min(k 1.01^k, 5) and the
  frontier weight decaying as 3 x 0.99^k, k = (t_r - tau) / 0.1 s. A particle with no frontier
  left is attracted to its teammates at the full weight. Attraction (``rendezvous_pull =
  "geodesic"``, the default) follows the grid path length to the meeting cell, the cell the
  particles of C_i can all reach soonest along grid paths (recomputed with the GAP, held
  between): with three robots
  or more, the inverse-square sum of eq:cooperativeBehavior (``"straight"``) is ruled by the
  nearest teammate, so particles settle in separate clusters, and straight pulls stall behind
  obstacles.
- F3, away from the commonly known obstacles within the influence radius.
- F4, toward the first auctioned task, only while the whole team is connected (beta_1 = 0 then).

>>> from epiplan.config import TeamConfig
>>> config = TeamConfig()
>>> round(rendezvous_weights(0.0, config)[1], 3), rendezvous_weights(1000.0, config)[1]
(-1.0, 5.0)
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from epiplan.config import TeamConfig
from epiplan.geometry.assignment import assign_frontiers
from epiplan.geometry.fields import (
    cooperative_force,
    force_weights,
    frontier_attraction,
    obstacle_repulsion,
    propagate_particles,
    task_attraction,
    total_force,
    unit_directions,
)
from epiplan.geometry.frontiers import frontier_mask
from epiplan.geometry.grid import CellState, cell_centers
from epiplan.planner.contact import Contact

__all__ = ["ParticleCache", "Particles", "advance", "rendezvous_weights", "reset"]

_UNIT_FLOOR = 1e-12


@dataclass(frozen=True, eq=False)
class Particles:
    """The team's particles ``positions`` ``(N, B, 2)`` (robot j - 1, behaviour b - 1), the
    predicted coverage ``seen`` (cells the common-belief particles have swept since the contact),
    the held frontier shares (flat cell indices per particle), the contact they come from and
    a ``digest`` of everything that made them (for caches)."""

    positions: np.ndarray
    seen: np.ndarray
    shares: tuple[tuple[np.ndarray, ...], ...]
    fields: tuple[tuple[np.ndarray | None, ...], ...]
    contact: Contact
    digest: bytes
    meeting: np.ndarray | None = None

    def position(self, robot: int, behaviour: int) -> np.ndarray:
        """p_j,b for robot ``robot`` and behaviour ``behaviour`` (both from 1)."""
        return self.positions[robot - 1, behaviour - 1]

    def lookahead(self, robot: int, behaviour: int, steps: int, step_length: float,
                  resolution: float) -> np.ndarray:
        """Where p_j,b heads: ``steps`` steps of ``step_length`` down its frontier field from
        its position (its position where it holds no field), for a controller's horizon."""
        point = self.position(robot, behaviour).copy()
        field = self.fields[robot - 1][behaviour - 1]
        if field is None:
            return point
        for _ in range(steps):
            direction = _downhill(field, point, self.seen.shape, resolution)
            if direction is None:
                break
            point = point + step_length * direction
        return point

    def common_beliefs(self, anchor: int) -> np.ndarray:
        """The positions of the common belief set C: every robot's particle ``anchor``."""
        return self.positions[:, anchor - 1]


class ParticleCache:
    """An explicit, opt-in memo of particle steps keyed by the digest of their inputs.

    Every robot computes the same particles from the same inputs; a simulator may hand one
    cache to all its planners so that the team computes each step once. Results are the same
    without it (a test checks), and it lives only as long as its owner keeps it."""

    def __init__(self) -> None:
        self._steps: dict[bytes, Particles] = {}

    def get(self, key: bytes) -> Particles | None:
        """The particles computed for ``key``, if any."""
        return self._steps.get(key)

    def put(self, key: bytes, particles: Particles) -> None:
        """Remember the particles of ``key`` (only the latest few steps are kept)."""
        if len(self._steps) > 64:
            self._steps.clear()
        self._steps[key] = particles


def reset(contact: Contact, behaviours: int) -> Particles:
    """At a contact every particle of robot j stands at robot j's shared pose; nothing is
    predicted seen beyond the merged map; no frontier is held."""
    positions = np.repeat(contact.positions[:, None, :], behaviours, axis=1).copy()
    positions.setflags(write=False)
    seen = contact.known.copy()
    empty = np.zeros(0, dtype=np.intp)
    shares = tuple(tuple(empty for _ in range(behaviours)) for _ in range(len(positions)))
    fields = tuple(tuple(None for _ in range(behaviours)) for _ in range(len(positions)))
    return Particles(positions, seen, shares, fields, contact, contact.digest)


def rendezvous_weights(time_since_contact: float, config: TeamConfig) -> tuple[float, float]:
    """(frontier weight beta_1, teammates' weight beta_2) at t_r = ``time_since_contact``:
    before tau, (3, -1): frontier pull and repulsion from C_i; after it the authors' ramp."""
    if time_since_contact < config.rendezvous_threshold:
        return config.frontier_weight, -config.teammate_weight
    ramp = (time_since_contact - config.rendezvous_threshold) / config.ramp_step
    growth = min(ramp * config.rendezvous_growth ** min(ramp, 1e4), config.rendezvous_weight_max)
    return config.frontier_weight * config.frontier_decay ** ramp, growth


def predicted_frontier(contact: Contact, seen: np.ndarray) -> np.ndarray:
    """The frontier of the particles' map: free (seen at the contact or swept since) cells
    beside cells nobody has predicted seen, on paths from the cells the team has seen free
    (``Contact.explorable``: not inside a known outline)."""
    states = np.where(contact.occupied, CellState.OCCUPIED,
                      np.where(seen, CellState.FREE, CellState.UNKNOWN))
    return frontier_mask(states) & contact.explorable


def _sample(cells: np.ndarray, limit: int) -> np.ndarray:
    """At most ``limit`` of the flat cell indices, evenly strided (deterministic)."""
    if len(cells) <= limit:
        return cells
    return cells[np.linspace(0, len(cells) - 1, limit).round().astype(np.intp)]


def _solve_shares(particles: Particles, frontier_cells: np.ndarray, anchor: int,
                  speeds: np.ndarray, config: TeamConfig, together: bool
                  ) -> tuple[tuple[np.ndarray, ...], ...]:
    """Every particle's share of the frontier by the configured reading of the GAP, or, for a
    team that must stay ``together``, one common share: the frontier cells within a lidar range
    of the frontier cell nearest the team's centre."""
    robots, behaviours = particles.positions.shape[:2]
    empty = np.zeros(0, dtype=np.intp)
    if len(frontier_cells) == 0:
        return tuple(tuple(empty for _ in range(behaviours)) for _ in range(robots))
    shape = particles.seen.shape
    if together:
        points = cell_centers(np.stack(np.unravel_index(frontier_cells, shape), axis=1),
                              config.map_resolution)
        centre = particles.common_beliefs(anchor).mean(axis=0)
        nearest = points[np.argmin(np.linalg.norm(points - centre, axis=1))]
        common = frontier_cells[np.linalg.norm(points - nearest, axis=1) <= config.lidar_range]
        return tuple(tuple(common for _ in range(behaviours)) for _ in range(robots))
    cells = _sample(frontier_cells, config.frontier_sample)
    points = cell_centers(np.stack(np.unravel_index(cells, shape), axis=1), config.map_resolution)
    solved: dict[bytes, np.ndarray] = {}

    def owners(columns: np.ndarray, column_speeds: np.ndarray) -> np.ndarray:
        key = columns.tobytes() + column_speeds.tobytes()
        if key not in solved:
            solved[key] = assign_frontiers(points, columns, column_speeds).owners
        return solved[key]

    shares = []
    for j in range(robots):
        row = []
        for b in range(behaviours):
            if config.gap_reading == "behaviour":
                columns = particles.positions[:, b]
                column_speeds = speeds[:, b]
            else:
                columns = particles.positions[:, anchor - 1].copy()
                column_speeds = speeds[:, anchor - 1].copy()
                columns[j] = particles.positions[j, b]
                column_speeds[j] = speeds[j, b]
            row.append(cells[owners(columns, column_speeds) == j])
        shares.append(tuple(row))
    return tuple(shares)


def _share_fields(contact: Contact, shares: tuple[tuple[np.ndarray, ...], ...],
                  moving: list[tuple[int, int]]) -> tuple[tuple[np.ndarray | None, ...], ...]:
    """For each moving particle, the grid path length from every cell to the nearest cell of
    its share, over the cells reachable on the contact's map (one multi-source Dijkstra per
    distinct share; None for the particles that stand still)."""
    from scipy.sparse import csgraph

    reachable = contact.reachable.reshape(-1)
    fields: list[list[np.ndarray | None]] = [[None] * len(row) for row in shares]
    computed: dict[bytes, np.ndarray | None] = {}
    for j, b in moving:
        sources = shares[j][b][reachable[shares[j][b]]]
        key = sources.tobytes()
        if key not in computed:
            computed[key] = None if len(sources) == 0 else csgraph.dijkstra(
                contact.graph, indices=sources, min_only=True)
        fields[j][b] = computed[key]
    return tuple(tuple(row) for row in fields)


def _meeting_field(contact: Contact, beliefs: np.ndarray, speeds: np.ndarray,
                   config: TeamConfig) -> np.ndarray:
    """The grid path length from every cell to the meeting cell: the reachable cell the
    common-belief particles ``beliefs`` (moving at ``speeds``) can all reach soonest, by grid
    paths on the contact's map (each particle starts from its cell, or the nearest reachable
    cell when its own is not). A cell no particle path reaches, such as the unseen inside of
    an obstacle, is never chosen; if no cell is reachable by all, the one reachable by most."""
    from scipy.sparse import csgraph

    reachable = np.flatnonzero(contact.reachable.reshape(-1))
    shape = contact.reachable.shape
    centres = cell_centers(np.stack(np.unravel_index(reachable, shape), axis=1),
                           config.map_resolution)
    sources = [int(reachable[np.argmin(np.linalg.norm(centres - point, axis=1))])
               for point in beliefs]
    lengths = csgraph.dijkstra(contact.graph, indices=sources)
    arrival = (lengths / np.maximum(speeds, _UNIT_FLOOR)[:, None])[:, reachable]
    reached = np.isfinite(arrival).sum(axis=0)
    latest = np.where(np.isfinite(arrival), arrival, 0.0).max(axis=0)
    target = reachable[np.lexsort((latest, -reached))[0]]
    return csgraph.dijkstra(contact.graph, indices=[int(target)], min_only=True)


def _toward_meeting(field: np.ndarray, position: np.ndarray, beliefs: np.ndarray,
                    shape: tuple[int, int], config: TeamConfig) -> np.ndarray:
    """The unit direction down the meeting field; off the field, straight to the centroid of C
    (nothing once within a cell of it)."""
    direction = _downhill(field, position, shape, config.map_resolution)
    if direction is not None:
        return direction
    cell = np.clip(np.floor(position[::-1] / config.map_resolution).astype(int), 0,
                   np.array(shape) - 1)
    if field[cell[0] * shape[1] + cell[1]] == 0:
        return np.zeros(2)  # at the meeting cell
    offset = beliefs.mean(axis=0) - position
    length = float(np.hypot(*offset))
    return offset / length if length > config.map_resolution else np.zeros(2)


_NEIGHBOURS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)])


def _downhill(field: np.ndarray, position: np.ndarray, shape: tuple[int, int],
              resolution: float) -> np.ndarray | None:
    """The unit direction from ``position`` toward the neighbouring cell where the path length
    ``field`` is least (None where the particle's cell is off the field)."""
    cell = np.clip(np.floor(position[::-1] / resolution).astype(int), 0, np.array(shape) - 1)
    here = field[cell[0] * shape[1] + cell[1]]
    if not np.isfinite(here):
        return None
    around = cell + _NEIGHBOURS
    inside = ((around >= 0) & (around < np.array(shape))).all(axis=1)
    around = around[inside]
    values = field[around[:, 0] * shape[1] + around[:, 1]]
    best = int(np.argmin(values))
    if values[best] >= here:
        return None
    goal = (around[best][::-1] + 0.5) * resolution
    offset = goal - position
    return offset / max(float(np.hypot(*offset)), _UNIT_FLOOR)


def _disc_offsets(radius: float, resolution: float) -> np.ndarray:
    reach = int(np.ceil(radius / resolution))
    rows, cols = np.mgrid[-reach:reach + 1, -reach:reach + 1]
    inside = np.hypot(rows, cols) * resolution <= radius
    return np.stack([rows[inside], cols[inside]], axis=1)


def _swept(seen: np.ndarray, centres: np.ndarray, config: TeamConfig) -> np.ndarray:
    """``seen`` with every cell within lidar range of the ``centres`` marked."""
    offsets = _disc_offsets(config.lidar_range, config.map_resolution)
    cells = np.floor(centres[:, ::-1] / config.map_resolution).astype(np.intp)
    stamped = (cells[:, None, :] + offsets[None, :, :]).reshape(-1, 2)
    inside = ((stamped >= 0) & (stamped < np.array(seen.shape))).all(axis=1)
    result = seen.copy()
    result[tuple(stamped[inside].T)] = True
    return result


def advance(particles: Particles, *, anchor: int, time: float, tick: int,
            speeds: Mapping[int, tuple[float, ...]] | np.ndarray, connected: bool,
            config: TeamConfig, together: bool = False, hold: bool = False,
            cache: ParticleCache | None = None) -> Particles:
    """The particles one step later (module docstring). ``time`` is the mission time, ``tick``
    the step count (the GAP is re-solved when ``tick`` is a multiple of the assignment period
    or nothing is held); ``speeds[j - 1][b - 1]``, robot j's behaviours as the team shared them;
    ``connected``: the whole team is connected now, so tasks attract (F4) and only the first
    particles move (the others are reset at every contact and never tracked meanwhile);
    ``hold``: a meeting of the anchor particles is in its grace period, so they wait where they
    are (robots behind them catch up at the meeting place) while the others go on."""
    speed_array = np.asarray(speeds, dtype=float)
    key = hashlib.blake2b(digest_size=16)
    for part in (particles.digest, np.array([anchor, tick, connected, together, hold]).tobytes(),
                 np.float64(time).tobytes(), speed_array.tobytes()):
        key.update(part)
    digest = key.digest()
    if cache is not None and (hit := cache.get(digest)) is not None:
        return hit
    result = _advanced(particles, anchor, time, tick, speed_array, connected, config, together,
                       hold, digest)
    if cache is not None:
        cache.put(digest, result)
    return result


def _advanced(particles: Particles, anchor: int, time: float, tick: int, speeds: np.ndarray,
              connected: bool, config: TeamConfig, together: bool, hold: bool, digest: bytes
              ) -> Particles:
    contact = particles.contact
    robots, behaviours = particles.positions.shape[:2]
    frontier = predicted_frontier(contact, particles.seen)
    frontier_cells = np.flatnonzero(frontier)
    held_empty = all(len(share) == 0 for row in particles.shares for share in row)
    particle_speeds = config.particle_speed_factor * speeds
    active = [(j, b) for j in range(robots) for b in range(1 if connected else behaviours)]
    moving = [(j, b) for j, b in active if not (hold and b == anchor - 1)]
    solving = tick % config.assignment_period == 0 or held_empty
    if solving:
        shares = _solve_shares(particles, frontier_cells, anchor, particle_speeds, config,
                               together)
        fields = (_share_fields(contact, shares, active) if config.frontier_pull == "geodesic"
                  else particles.fields)
    else:
        flat = frontier.reshape(-1)
        shares = tuple(tuple(share[flat[share]] for share in row) for row in particles.shares)
        fields = particles.fields
    frontier_weight, teammate_weight = rendezvous_weights(time - contact.time, config)
    positions = particles.positions[[j for j, _ in moving], [b for _, b in moving]]
    beliefs = particles.common_beliefs(anchor)
    shape = particles.seen.shape
    f1 = np.zeros_like(positions)
    for row, (j, b) in enumerate(moving):
        share = shares[j][b]
        field = fields[j][b] if config.frontier_pull == "geodesic" else None
        direction = None if field is None else _downhill(field, positions[row], shape,
                                                         config.map_resolution)
        if direction is not None:
            f1[row] = direction
        elif len(share):
            points = cell_centers(np.stack(np.unravel_index(share, shape), axis=1),
                                  config.map_resolution)
            f1[row] = frontier_attraction(positions[row:row + 1], points, np.zeros(len(points)))[0]
    no_frontier = len(frontier_cells) == 0
    meeting = particles.meeting
    if (teammate_weight > 0 or no_frontier) and config.rendezvous_pull == "geodesic":
        if meeting is None or solving:
            meeting = _meeting_field(contact, beliefs, particle_speeds[:, anchor - 1], config)
        f2 = np.array([_toward_meeting(meeting, p, beliefs, shape, config) for p in positions])
    else:
        meeting = None
        f2 = unit_directions(cooperative_force(positions, beliefs, 1.0))
    f3 = unit_directions(obstacle_repulsion(positions, contact.obstacle_points,
                                  config.obstacle_influence_radius))
    targets = positions.copy()
    has_task = np.zeros(len(moving), dtype=bool)
    if connected:
        for row, (j, _) in enumerate(moving):
            queue = [task for task in contact.queues[j] if task.identifier not in contact.done]
            if queue:
                targets[row] = queue[0].position
                has_task[row] = True
    f4 = task_attraction(positions, targets, has_task)
    beta_2 = config.rendezvous_weight_max if no_frontier else teammate_weight
    weights = force_weights(has_task, frontier_weight, beta_2, config.obstacle_weight,
                            config.task_weight)
    total = total_force([unit_directions(f1), f2, f3, unit_directions(f4)], weights)
    step_speeds = np.array([particle_speeds[j, b] for j, b in moving])
    moved = propagate_particles(positions, total, step_speeds, config.time_step)
    margin = config.robot_radius
    width, height = shape[1] * config.map_resolution, shape[0] * config.map_resolution
    moved = np.clip(moved, [margin, margin], [width - margin, height - margin])
    new_positions = particles.positions.copy()
    new_positions[[j for j, _ in moving], [b for _, b in moving]] = moved
    new_positions.setflags(write=False)
    seen = _swept(particles.seen, new_positions[:, anchor - 1], config)
    return Particles(new_positions, seen, shares, fields, contact, digest, meeting)
