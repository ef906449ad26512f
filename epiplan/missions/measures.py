"""What happens to the rendezvous in a mission, measured from the truth and the planners' reports.

The mission driver feeds :class:`RendezvousMeasures` every step with the true poses, the true
speed caps, whether the true communication graph is connected, and each planner's
:class:`~epiplan.contract.Report` (never a log line). The measures:

- a **meeting** is a distinct (contact, anchor) pair at which at least one robot applies a_0
  (a reunion of the whole team in a meeting's grace period is a_0 with everyone there, the
  paper's case iv); ``meetings`` counts them;
- ``meetings_attended``: meetings at which every robot that had not failed by then was in
  truth within :data:`ATTENDANCE_DISTANCE` (2.5 m, a quarter of the paper's 10 m range,
  whatever presence rule the planner uses) of its own anchor particle p_ii,a at some step
  from the meeting's start to the end of the protocol's grace period, while the particles
  still came from the meeting's contact;
- an **advance** is a step at which the team's anchor index increases (a jump of k counts
  once); ``advances_unfailed``: advances at which no robot judged absent (outside the present
  set of an a_0 applied at that step) had failed in truth, that is, advances no failure
  explains. A robot has failed in truth when its speed cap is below the nominal one;
- a **separation** is a period with the true graph disconnected; ``reunions_late``:
  separations that ended after the team's anchor advanced during them;
- ``lag_p90``: the 90th percentile of the distance from a robot to the particle it tracks,
  over robots not failed and steps apart (NaN when the team never parted);
  ``time_apart``: the share of the mission's steps with the graph disconnected.

>>> import numpy as np
>>> from epiplan.contract import Meeting, Report
>>> measures = RendezvousMeasures(robots=2, nominal_speed=2.0, grace=0.0)
>>> own = np.zeros((3, 2))
>>> apart = [Report(1, 1.0, 1, 1, 0.0, own), Report(2, 1.0, 1, 1, 0.0, own)]
>>> measures.step(1.0, np.zeros((2, 3)), np.array([2.0, 2.0]), False, apart)
>>> met = Meeting(0.0, 1, 2.0, frozenset({1}))
>>> measures.step(2.0, np.zeros((2, 3)), np.array([2.0, 2.0]), False,
...               [Report(1, 2.0, 2, 2, 0.0, own, met), Report(2, 2.0, 2, 2, 0.0, own)])
>>> measures.step(3.0, np.zeros((2, 3)), np.array([2.0, 2.0]), True, apart)
>>> values = measures.values()
>>> values["meetings"], values["advances"], values["advances_unfailed"], values["reunions_late"]
(1, 1, 1, 1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from epiplan.contract import Report

__all__ = ["ATTENDANCE_DISTANCE", "MEASURES", "RendezvousMeasures"]

ATTENDANCE_DISTANCE = 2.5
"""m: a robot within this of its anchor particle attended the meeting (fixed, whatever the
planner's own presence rule)."""

MEASURES = ("meetings", "meetings_attended", "advances", "advances_unfailed", "separations",
            "reunions_late", "lag_p90", "time_apart")
"""The fields :meth:`RendezvousMeasures.values` returns, in the order results show them."""


@dataclass
class _Meeting:
    """A meeting seen so far (pending or judged): its start, its anchor, who attended, and
    whether a planner has judged it."""

    contact: float
    start: float
    anchor: int
    expected: frozenset[int]  # robots (0-based) not failed in truth at the start
    attended: set[int] = field(default_factory=set)
    judged: bool = False


class RendezvousMeasures:
    """Accumulates the rendezvous measures of one mission, one :meth:`step` per step.

    ``nominal_speed`` is the speed cap of a robot that has not failed; ``grace`` the protocol's
    grace period in seconds (0 when meetings are judged at once), during which attendance of a
    meeting still counts."""

    def __init__(self, robots: int, nominal_speed: float, grace: float) -> None:
        self.robots = robots
        self.nominal_speed = nominal_speed
        self.grace = grace
        self._meetings: dict[tuple[float, int], _Meeting] = {}
        self._anchor: int | None = None
        self._advances = 0
        self._advances_unfailed = 0
        self._separations = 0
        self._late = 0
        self._advanced_while_apart = False
        self._was_connected = True
        self._apart_steps = 0
        self._steps = 0
        self._lags: list[float] = []

    def step(self, time: float, poses: np.ndarray, caps: np.ndarray, connected: bool,
             reports: Sequence[Report]) -> None:
        """Take in one step: true ``poses`` ``(N, 3)``, true speed ``caps`` ``(N,)``, whether
        the true graph is ``connected``, and every planner's report of the step."""
        failed = np.asarray(caps) < self.nominal_speed
        self._steps += 1
        self._separation(connected)
        applied = [r.meeting for r in reports if r.meeting is not None]
        for meeting in [*applied, *(r.pending for r in reports if r.pending is not None)]:
            key = (meeting.contact, meeting.anchor)
            if key not in self._meetings:
                expected = frozenset(int(i) for i in np.flatnonzero(~failed))
                self._meetings[key] = _Meeting(meeting.contact, meeting.start, meeting.anchor,
                                               expected)
        for report in reports:
            if (meeting := report.meeting) is None:
                continue
            seen = self._meetings[(meeting.contact, meeting.anchor)]
            seen.judged = True
            i = report.robot - 1
            if meeting.particle is not None and i in seen.expected and np.linalg.norm(
                    poses[i, :2] - np.asarray(meeting.particle)) <= ATTENDANCE_DISTANCE:
                seen.attended.add(i)  # at its particle when it judged (a reunion resets them)
        self._attendance(time, poses, reports)
        anchors = [r.anchor for r in reports if r.anchor is not None]
        anchor = max(anchors) if anchors else None
        if anchor is not None and self._anchor is not None and anchor > self._anchor:
            self._advances += 1
            absent = {j for m in applied for j in range(1, self.robots + 1)
                      if j not in m.present}
            if not any(failed[j - 1] for j in absent):
                self._advances_unfailed += 1
            if not connected:
                self._advanced_while_apart = True
        if anchor is not None:
            self._anchor = anchor
        if not connected:
            self._apart_steps += 1
            self._lags += [float(np.linalg.norm(poses[r.robot - 1, :2]
                                                - r.own_particles[r.track - 1]))
                           for r in reports
                           if r.own_particles is not None and not failed[r.robot - 1]]

    def _separation(self, connected: bool) -> None:
        if not connected and self._was_connected:
            self._separations += 1
            self._advanced_while_apart = False
        elif connected and not self._was_connected and self._advanced_while_apart:
            self._late += 1
        self._was_connected = connected

    def _attendance(self, time: float, poses: np.ndarray, reports: Sequence[Report]) -> None:
        for meeting in self._meetings.values():
            if time > meeting.start + self.grace + 1e-9:
                continue
            for report in reports:
                i = report.robot - 1
                if (report.own_particles is None or i not in meeting.expected
                        or report.contact != meeting.contact):
                    continue
                particle = report.own_particles[meeting.anchor - 1]
                if np.linalg.norm(poses[i, :2] - particle) <= ATTENDANCE_DISTANCE:
                    meeting.attended.add(i)

    def values(self) -> dict[str, float | int]:
        """The measures (module docstring), as plain numbers."""
        judged = [m for m in self._meetings.values() if m.judged]
        attended = sum(m.attended >= m.expected for m in judged)
        lag = float(np.percentile(self._lags, 90)) if self._lags else math.nan
        return {
            "meetings": len(judged), "meetings_attended": attended,
            "advances": self._advances, "advances_unfailed": self._advances_unfailed,
            "separations": self._separations, "reunions_late": self._late,
            "lag_p90": round(lag, 3), "time_apart": round(self._apart_steps
                                                          / max(self._steps, 1), 4),
        }
