"""The data of the last whole-team contact: what every robot shares, and so every particle uses.

When the whole team is connected, every robot receives every teammate's message within the
step and builds the same :class:`Contact` from the same messages (its own included): the maps
merged by the most confident cell (``OccupancyGrid.merged_with``, commutative, so the order of
merging does not matter), the robots' poses and speed caps, and the known tasks, auctioned. While
the team is apart, particles are propagated from this contact only, so every robot computes the
same particles.

>>> import numpy as np
>>> from epiplan.config import TeamConfig
>>> grid, hits = np.zeros((100, 100)), np.zeros((100, 100), dtype=bool)
>>> contact = Contact.from_messages(TeamConfig(), 0.0, [
...     Message(1, 0.0, np.array([1.0, 1.0, 0.0]), 2.0, 1, None, False, grid, hits, (),
...             frozenset()),
...     Message(2, 0.0, np.array([2.0, 1.0, 0.0]), 1.0, 1, None, False, grid, hits, (),
...             frozenset())])
>>> contact.speed_caps, contact.positions.tolist()
((2.0, 1.0), [[1.0, 1.0], [2.0, 1.0]])
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Any

import numpy as np
from scipy import ndimage

from epiplan.config import TeamConfig
from epiplan.contract import Message, SeenTask
from epiplan.geometry.astar import grid_graph, traversable_mask
from epiplan.geometry.grid import CellState, cell_centers
from epiplan.geometry.occupancy import OccupancyGrid, OccupancySettings
from epiplan.tasks import Task, auction_tasks

__all__ = ["Contact"]


@dataclass(frozen=True, eq=False)
class Contact:
    """One whole-team contact, the same for every robot of the team.

    ``log_odds``: the merged map; ``poses`` ``(N, 3)``; ``speed_caps[j - 1]``; ``queues[j - 1]``,
    robot j's auctioned tasks; ``done``: the tasks known done; ``digest`` identifies the contact
    (a hash of everything above), so particle caches can key on it."""

    config: TeamConfig
    time: float
    log_odds: np.ndarray
    hits: np.ndarray
    poses: np.ndarray
    speed_caps: tuple[float, ...]
    queues: tuple[tuple[Task, ...], ...]
    done: frozenset[int]
    digest: bytes

    @classmethod
    def from_messages(cls, config: TeamConfig, time: float, messages: Sequence[Message]
                      ) -> Contact:
        """The contact every member builds from the team's messages of this step."""
        ordered = sorted(messages, key=lambda message: message.sender)
        settings = OccupancySettings(resolution=config.map_resolution)
        width = ordered[0].log_odds.shape[1] * config.map_resolution
        height = ordered[0].log_odds.shape[0] * config.map_resolution
        merged = OccupancyGrid(width, height, settings, ordered[0].log_odds)
        for message in ordered[1:]:
            merged = merged.merged_with(OccupancyGrid(width, height, settings, message.log_odds))
        log_odds = merged.log_odds
        log_odds.setflags(write=False)
        hits = np.logical_or.reduce([message.obstacles for message in ordered])
        hits.setflags(write=False)
        poses = np.array([message.pose for message in ordered], dtype=float)
        poses.setflags(write=False)
        caps = tuple(float(message.speed_cap) for message in ordered)
        done = frozenset().union(*(message.done for message in ordered))
        known: dict[int, SeenTask] = {}
        for message in ordered:
            for task in message.tasks:
                known.setdefault(task.identifier, task)
        open_tasks = tuple(Task(task.identifier, task.position)
                           for _, task in sorted(known.items()) if task.identifier not in done)
        queues = auction_tasks(open_tasks, poses[:, :2], np.array(caps)) if open_tasks else (
            ((),) * len(ordered))
        digest = hashlib.blake2b(digest_size=16)
        digest.update(np.float64(time).tobytes())
        digest.update(np.ascontiguousarray(log_odds).tobytes())
        digest.update(np.packbits(hits).tobytes())
        digest.update(poses.tobytes())
        digest.update(np.array(caps).tobytes())
        digest.update(repr([[t.identifier for t in queue] for queue in queues]).encode())
        digest.update(repr(sorted(done)).encode())
        return cls(config, float(time), log_odds, hits, poses, caps, tuple(queues), done,
                   digest.digest())

    @property
    def positions(self) -> np.ndarray:
        """The robots' positions ``(N, 2)`` at the contact."""
        return self.poses[:, :2]

    @property
    def settings(self) -> OccupancySettings:
        """The occupancy settings of the merged map."""
        return OccupancySettings(resolution=self.config.map_resolution)

    @cached_property
    def states(self) -> np.ndarray:
        """``CellState`` of every cell of the merged map."""
        grid = OccupancyGrid(self.log_odds.shape[1] * self.config.map_resolution,
                             self.log_odds.shape[0] * self.config.map_resolution, self.settings,
                             self.log_odds)
        return grid.states()

    @cached_property
    def known(self) -> np.ndarray:
        """The cells the team had observed (free or occupied) at the contact."""
        return self.states != CellState.UNKNOWN

    @cached_property
    def occupied(self) -> np.ndarray:
        """The commonly known occupied cells (occupied on the merged map, or ever hit)."""
        return (self.states == CellState.OCCUPIED) | self.hits

    @cached_property
    def obstacle_points(self) -> np.ndarray:
        """Centres of the commonly known occupied cells and of the ring around the map: the
        set O of F3."""
        rows, cols = self.occupied.shape
        ring = np.ones((rows + 2, cols + 2), dtype=bool)
        ring[1:-1, 1:-1] = False
        resolution = self.config.map_resolution
        return np.concatenate([cell_centers(self.occupied, resolution),
                               cell_centers(np.argwhere(ring) - 1, resolution)])

    @cached_property
    def graph(self) -> Any:
        """The 8-connected grid graph (scipy sparse, edge lengths in metres) over the
        reachable cells, for the particles' path lengths (read-only by convention)."""
        return self._paths[1]

    @cached_property
    def reachable(self) -> np.ndarray:
        """Cells a particle's path may use: at least the particle clearance from every commonly
        known occupied cell and from the wall around the map (unknown cells count as
        reachable). Wider than F3's influence radius, so a particle following its path is not
        pushed back by F3."""
        return self._paths[0]

    @cached_property
    def _paths(self) -> tuple[np.ndarray, Any]:
        """``reachable`` and ``graph``, shared by every contact with the same obstacles."""
        return _reachable_and_graph(np.packbits(self.occupied).tobytes(), self.occupied.shape,
                                    self.config.particle_clearance, self.config.map_resolution)

    @cached_property
    def explorable(self) -> np.ndarray:
        """The reachable cells joined by grid paths to a cell the team has seen free. The
        unseen inside of an obstacle whose outline is known counts as reachable (it is
        unknown), but no path leads there: a frontier the particles' predicted scans make
        inside it must not pull a particle through the outline."""
        labels = self.components
        seen_free = self.reachable & (self.states == CellState.FREE)
        return self.reachable & np.isin(labels, np.unique(labels[seen_free]))

    @cached_property
    def components(self) -> np.ndarray:
        """The parts of ``graph``, labelled 1, 2, ... on the reachable cells (0 elsewhere). The
        graph cuts no corner, so they are the 4-connected regions of ``reachable``."""
        labels, _ = ndimage.label(self.reachable)
        return labels


@lru_cache(maxsize=8)
def _reachable_and_graph(occupied: bytes, shape: tuple[int, int], clearance: float,
                         resolution: float) -> tuple[np.ndarray, Any]:
    """The reachable cells (read-only) and their grid graph for a packed occupied mask. They
    depend on the commonly known obstacles alone, which change far less often than the team
    meets: while connected every robot builds a contact at every step, and they share these."""
    cells = np.unpackbits(np.frombuffer(occupied, dtype=np.uint8),
                          count=shape[0] * shape[1]).reshape(shape).astype(bool)
    walled = np.pad(cells, 1, constant_values=True)  # the map's edge is a wall
    reachable = traversable_mask(walled, clearance=clearance, resolution=resolution)[1:-1, 1:-1]
    reachable.setflags(write=False)
    return reachable, grid_graph(reachable, resolution)
