"""The moments a mission's pictures are drawn at: its failures, the meetings of the anchor
particles (when they meet and wait, who was there when the meeting was judged, where the
anchor went), the team's partings and reunions, and its end.

:func:`mission_moments` reads them off the step records (the simulator's events, the planners'
own log lines and decisions), and :func:`chosen_moments` keeps the ones a few panels can show:
the failures first, then the first meeting, the anchor moves, the first reunion and parting,
and always the end, in time order.

>>> [m.kind for m in chosen_moments([Moment(3.0, 5, "end", "end"),
...                                  Moment(1.0, 2, "failure", "A1 fails")], 4)]
['failure', 'end']
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from epiplan.missions.records import StepRecord

__all__ = ["Moment", "chosen_moments", "failed_by", "mission_moments"]

_FAILURE = re.compile(r"^A(\d+) fails: at most ([\d.]+) m/s$")
_MEETING = re.compile(r"^A(\d+): meeting of particles (\d+): (present|absent), anchor now "
                      r"(\S+)$")
_PRIORITY = ("failure", "meeting", "waiting", "advance", "reunion", "parting", "start")


@dataclass(frozen=True)
class Moment:
    """Something that happened at ``time`` (record ``index``): its ``kind`` (failure, meeting
    judged, waiting (anchor particles met, waiting for their robots), advance, reunion,
    parting, start, end) and a ``label`` in words for the panel's title."""

    time: float
    index: int
    kind: str
    label: str


def mission_moments(records: Sequence[StepRecord]) -> list[Moment]:
    """Every moment of the mission, in time order (module docstring)."""
    moments: list[Moment] = []
    if not records:
        return moments
    moments.append(Moment(records[0].time, 0, "start", "start"))
    anchor = records[0].anchors[0] if records[0].anchors else None
    connected = records[0].connected
    waited: set[int] = set()
    for index, record in enumerate(records):
        at = record.time
        opened = {a for a in record.waiting if a is not None} - waited
        waited = {a for a in record.waiting if a is not None}
        for anchor_met in sorted(opened):
            moments.append(Moment(at, index, "waiting",
                                  f"particles {anchor_met} meet; they wait for the robots"))
        for event in record.events:
            failure = _FAILURE.match(event)
            if failure:
                moments.append(Moment(at, index, "failure",
                                      f"A{failure[1]} fails ({failure[2]} m/s)"))
        meetings = [m for m in map(_MEETING.match, record.events) if m]
        now = record.anchors[0] if record.anchors else None
        if meetings:
            present = sorted(f"A{m[1]}" for m in meetings if m[3] == "present")
            absent = sorted(f"A{m[1]}" for m in meetings if m[3] == "absent")
            who = [", ".join(present) + " there"] if present else []
            who += [", ".join(absent) + " absent"] if absent else []
            label = f"meeting {meetings[0][2]}: " + "; ".join(who)
            if now is not None and anchor is not None and now > anchor:
                label += f", anchor {anchor}→{now}"
            moments.append(Moment(at, index, "meeting", label))
        elif now is not None and anchor is not None and now > anchor:
            moments.append(Moment(at, index, "advance", f"anchor {anchor}→{now}"))
        if now is not None:
            anchor = now
        if "rendezvous" in record.events:
            moments.append(Moment(at, index, "reunion", "team reunited"))
        elif connected and not record.connected:
            moments.append(Moment(at, index, "parting", "team parts"))
        connected = record.connected
    moments.append(Moment(records[-1].time, len(records) - 1, "end", "end"))
    return moments


def chosen_moments(moments: Sequence[Moment], panels: int) -> list[Moment]:
    """At most ``panels`` moments, one per record: the end, then round by round the next moment
    of each kind in :data:`_PRIORITY` order (the first failure, the first meeting, ..., then
    the second of each); returned in time order. Around the first failure (or meeting), the
    story's turn, the reunion after it and the parting before it come first."""
    ends = [m for m in moments if m.kind == "end"]
    chosen = ends[-1:]
    turns = [m.time for m in moments if m.kind == "failure"] or [
        m.time for m in moments if m.kind == "meeting"]
    turn = turns[0] if turns else None

    def order(moment: Moment) -> tuple[bool, float]:
        if turn is not None and moment.kind == "reunion":
            return moment.time < turn, moment.time
        if turn is not None and moment.kind == "parting":
            return moment.time > turn, -moment.time
        return False, moment.time

    ranked = []
    for kind in _PRIORITY:
        of_kind = sorted((m for m in moments if m.kind == kind), key=order)
        ranked += [(rank, _PRIORITY.index(kind), m) for rank, m in enumerate(of_kind)]
    for *_, moment in sorted(ranked, key=lambda item: (item[0], item[1])):
        if len(chosen) >= panels:
            break
        if all(m.index != moment.index for m in chosen):
            chosen.append(moment)
    return sorted(chosen, key=lambda m: (m.time, m.kind == "end"))


def failed_by(moments: Sequence[Moment], time: float) -> set[int]:
    """The robots (from 1) that have failed at or before ``time``."""
    return {int(re.match(r"A(\d+)", m.label)[1]) for m in moments  # type: ignore[index]
            if m.kind == "failure" and m.time <= time + 1e-9}
