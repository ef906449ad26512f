"""RobotPlanner's two phases, driven by hand: hand-built observations in, its messages out,
hand-picked inboxes in, commands out, with no simulator. Failures, the order of the phases, the
connected start, meetings of the anchor particles and task detours."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from epiplan.contract import Meeting
from epiplan.planner import Command, Message, Observation, RobotPlanner, SeenTask, TeamConfig

SIZE = 20.0  # m: every planner's map is SIZE x SIZE
CONFIG = TeamConfig(robots=2)
APART_START = [[6.0, 10.0], [14.0, 10.0]]  # in range (10 m), beyond the meeting distance
CLOSE_START = [[5.0, 10.0], [6.0, 10.0]]  # well within the meeting distance


def observation(time: float, position, speed_cap: float = CONFIG.max_speed,
                tasks: tuple[SeenTask, ...] = ()) -> Observation:
    """Four 1 m beams from ``position`` (heading 0) that hit nothing."""
    pose = np.array([*np.asarray(position, dtype=float)[:2], 0.0])
    beams = pose[:2] + np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    return Observation(time, pose, beams, np.zeros(4, dtype=bool), speed_cap, tasks)


def connected_team(positions, config: TeamConfig = CONFIG) -> list[RobotPlanner]:
    """Planners that have taken their first step together, every message heard."""
    planners = [RobotPlanner(config, robot, np.array([*position, 0.0]), SIZE, SIZE)
                for robot, position in enumerate(positions, start=1)]
    messages = [planner.observe(observation(0.0, position))
                for planner, position in zip(planners, positions, strict=True)]
    for planner in planners:
        planner.act([m for m in messages if m.sender != planner.robot])
    assert all(planner.connected for planner in planners)
    return planners


def apart_step(planner: RobotPlanner, time: float, position=None, speed_cap=None,
               tasks: tuple[SeenTask, ...] = ()) -> tuple[Message, Command]:
    """One step of a robot that hears nobody, standing at ``position`` (default: on the
    particle it tracks)."""
    where = planner.tracked_particle() if position is None else position
    cap = planner.speed_cap if speed_cap is None else speed_cap
    message = planner.observe(observation(time, where, cap, tasks))
    return message, planner.act([])


def epiplan_error_raised(info: pytest.ExceptionInfo) -> bool:
    """Whether the raised error belongs to epiplan's error tree (EpiplanError), checked by name
    so that this file imports only the planner's stable API."""
    return any(cls.__name__ == "EpiplanError" for cls in type(info.value).__mro__)


# -- (a) the robot's own failure ----------------------------------------------------------------


@pytest.mark.parametrize(("cap", "behaviour"), [(1.5, 2), (1.0, 2), (0.7, 3), (0.5, 3)])
def test_a_lower_speed_cap_apart_moves_the_robot_to_a_slower_particle(cap, behaviour):
    """A lower speed cap while apart is the robot's own failure: it tracks the fastest
    particle it can still follow and its next message says so (``failed_to``), once; its
    teammates can only see the failure through that field."""
    planner = connected_team(APART_START)[0]
    message, _ = apart_step(planner, 0.25)
    assert not planner.connected and planner.decisions().track == 1
    assert message.failed_to is None and message.track == 1
    message, command = apart_step(planner, 0.5, speed_cap=cap)
    assert message.failed_to == behaviour == message.track == planner.decisions().track
    assert message.speed_cap == cap
    assert 0.0 <= command.linear_speed <= cap
    assert any(entry.startswith("failure") for entry in planner.log)
    message, _ = apart_step(planner, 0.75, speed_cap=cap)  # the failure is news only once
    assert message.failed_to is None and message.track == behaviour


def test_a_cap_the_tracked_particle_still_fits_is_no_change_of_particle():
    """A cap at the tracked particle's speed (or above it) leaves the robot on its particle:
    ``failed_to`` marks a change of particle, not every lower cap."""
    planner = connected_team(APART_START)[0]
    apart_step(planner, 0.25)
    message, _ = apart_step(planner, 0.5, speed_cap=CONFIG.behaviour_speeds[0])
    assert message.failed_to is None and planner.decisions().track == 1
    message, _ = apart_step(planner, 0.75, speed_cap=1.2)
    assert message.failed_to == 2
    message, _ = apart_step(planner, 1.0, speed_cap=1.0)  # particle 2 goes at 1 m/s: still fits
    assert message.failed_to is None and planner.decisions().track == 2


def test_a_failure_while_connected_is_shared_not_announced():
    """While the team is connected a failure sends no ``failed_to``: the whole team reads the
    new cap from the message at once and every robot keeps particle 1, now at the slower
    speeds (the model stays f_0)."""
    first, second = connected_team(APART_START)
    mine = first.observe(observation(0.25, APART_START[0], speed_cap=1.0))
    theirs = second.observe(observation(0.25, APART_START[1]))
    assert mine.failed_to is None and mine.track == 1 and mine.speed_cap == 1.0
    command = first.act([theirs])
    second.act([mine])
    assert first.connected and first.decisions().track == second.decisions().track == 1
    assert first.epistemic.speeds[0] == second.epistemic.speeds[0] == (1.0, 0.5, 0.5)
    assert second.epistemic.speeds[1] == (2.0, 1.0, 0.5)
    assert 0.0 <= command.linear_speed <= 1.0


# -- (b), (c) the order of the phases and the connected start -----------------------------------


def test_act_before_observe_is_an_error_naming_the_robot():
    """``act`` needs the robot's own message of the step, so calling it first is a clear
    error (an EpiplanError naming the robot), not a silent command from nothing."""
    planner = RobotPlanner(CONFIG, 2, np.array([5.0, 5.0, 0.0]), SIZE, SIZE)
    with pytest.raises(ValueError, match=r"robot A2: act before observe") as info:
        planner.act([])
    assert epiplan_error_raised(info)


def test_the_team_must_start_connected():
    """The particles start from a whole-team contact; a first step without every teammate's
    message has nothing to start them from, so it is a clear error, not a guess."""
    config = TeamConfig(robots=3)
    planners = [RobotPlanner(config, robot, np.array([4.0 + robot, 5.0, 0.0]), SIZE, SIZE)
                for robot in (1, 2, 3)]
    messages = [planner.observe(observation(0.0, planner.pose)) for planner in planners]
    with pytest.raises(ValueError, match=r"robot A1: the team must start connected") as info:
        planners[0].act([])
    assert epiplan_error_raised(info)
    with pytest.raises(ValueError, match=r"robot A3: the team must start connected"):
        planners[2].act([messages[0]])  # one teammate of two is not the team
    assert planners[1].act([messages[0], messages[2]]) is not None  # every teammate: it starts
    assert planners[1].connected


# -- (d) meetings of the anchor particles -------------------------------------------------------


def to_the_meeting(planners: list[RobotPlanner]) -> float:
    """Drive the robots apart, each standing on the particle it tracks and hearing nobody,
    until their anchor particles are within the meeting distance; the time of the next step.
    Checks on the way that no meeting happened before."""
    time = 0.0
    for _ in range(40):
        time += CONFIG.time_step
        gap = np.linalg.norm(planners[0].tracked_particle() - planners[1].tracked_particle())
        if gap <= CONFIG.meeting_distance:
            return time
        for planner in planners:
            message, _ = apart_step(planner, time)
            assert message.present and planner.decisions().anchor == 1
            assert not any("meeting" in entry for entry in planner.log)
    raise AssertionError("the anchor particles never came within the meeting distance")


RENDEZVOUS_SOON = dataclasses.replace(CONFIG, rendezvous_threshold=0.5)  # tau: 0.5 s, not 40
GRACE = CONFIG.meeting_grace  # s: a meeting is judged this long after it starts (8 s)
STEP = CONFIG.time_step
TOLERANCE = 1e-9  # s: the planner's own slack on the end of the grace


def in_grace(time: float, start: float, grace: float = GRACE) -> bool:
    """Whether a step at ``time`` is inside the grace of a meeting started at ``start`` (the
    meeting is judged at the first step at or after start + grace)."""
    return time < start + grace - TOLERANCE


def away_from(planner: RobotPlanner, metres: float) -> np.ndarray:
    """A point ``metres`` above the particle the robot tracks (off it, whatever its heading)."""
    return planner.tracked_particle() + np.array([0.0, metres])


def test_anchor_particles_meeting_with_a_teammate_absent_advance_the_anchor():
    """When the anchor particles meet and a teammate is not at its particle for the whole
    grace period (nobody hears it there), the meeting is judged when the grace ends: a_0 then
    a_1, every robot moves on to the next particles at the same step, the present one and the
    absent one alike, so their common belief stays the same. Before that the anchor stays."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    start = time = to_the_meeting([first, second])
    while in_grace(time, start):
        here, _ = apart_step(first, time)
        absent, _ = apart_step(second, time, position=away_from(
            second, 2.0 * CONFIG.presence_distance))
        assert here.present and not absent.present
        assert first.decisions().anchor == second.decisions().anchor == 1
        assert not any("meeting" in entry for entry in first.log + second.log)
        time += STEP
    apart_step(first, time)
    apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
    assert first.decisions().anchor == second.decisions().anchor == 2
    assert first.decisions().track == second.decisions().track == 2
    assert "meeting of particles 1: present, anchor now 2" in first.log
    assert "meeting of particles 1: absent, anchor now 2" in second.log
    assert first.decisions().common_belief_set == ("p11_2", "p12_2")


def test_anchor_particles_meeting_with_everyone_present_keep_the_anchor():
    """The same meeting with every robot on its particle: they are then within range, hear
    each other (every teammate's message says present) and reunite at the step the meeting
    starts, the paper's case iv: the anchor stays at the first particles, no a_1 is applied,
    and the report is a meeting with everyone present at the particle it was about (a reunion
    inside a grace period is pinned below)."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    time = to_the_meeting([first, second])
    mine = first.observe(observation(time, first.tracked_particle()))
    theirs = second.observe(observation(time, second.tracked_particle()))
    assert mine.present and theirs.present
    assert np.linalg.norm(mine.pose[:2] - theirs.pose[:2]) <= CONFIG.communication_range
    first.act([theirs])
    second.act([mine])
    for planner in (first, second):
        assert planner.connected and "reunion: particles reset" in planner.log
        assert planner.decisions().anchor == planner.decisions().track == 1
        assert not any("meeting" in entry for entry in planner.log)
        report = planner.report()
        assert report.pending is None
        assert report.meeting == Meeting(0.0, 1, time, frozenset({1, 2}))
        assert np.allclose(report.meeting.particle, mine.pose[:2] if planner is first
                           else theirs.pose[:2])


@pytest.mark.parametrize("teammate_present", [True, False])
def test_a_heard_teammate_is_not_the_whole_team_at_a_meeting(teammate_present):
    """Three robots: through a meeting's grace period robot 1 hears robot 2 (its message
    saying present or not) but never robot 3, so someone is missing either way and the anchor
    advances when the grace ends: a teammate's word that it is present does not make a part
    of the team the whole of it."""
    config = TeamConfig(robots=3, rendezvous_threshold=STEP)  # particles seek each other at once
    planners = connected_team([[5.0, 10.0], [6.0, 10.0], [7.0, 10.0]], config)
    first, second = planners[:2]
    start = time = STEP  # the particles start within the meeting distance
    while True:
        mine = first.observe(observation(time, first.tracked_particle()))
        theirs = second.observe(observation(time, second.tracked_particle()))
        assert mine.present and theirs.present
        first.act([dataclasses.replace(theirs, present=teammate_present)])
        second.act([mine])
        if time == start:
            assert "communication with A2" in first.log
        if not in_grace(time, start):
            break
        assert first.decisions().anchor == 1
        assert first.report().pending == Meeting(0.0, 1, start)
        time += STEP
    assert "meeting of particles 1: present, anchor now 2" in first.log
    assert first.report().meeting == Meeting(
        0.0, 1, start, frozenset({1, 2} if teammate_present else {1}))
    assert first.decisions().anchor == first.decisions().track == 2
    assert first.decisions().believed == {2: 2, 3: 2}


def test_meetings_at_the_last_particles_keep_the_anchor():
    """Particles left close together meet at every anchor in turn, each judged a grace period
    after it starts; at the last particles a meeting someone misses changes nothing: there is
    no particle left to advance to, so the anchor stays at the last one, and that meeting is
    judged once per anchor and contact, not repeated."""
    planner = connected_team(CLOSE_START, RENDEZVOUS_SOON)[0]
    judged: list[tuple[float, int, int]] = []  # (time, anchor met, anchor after)
    time = 0.0
    while time < 36.0:
        time += STEP
        apart_step(planner, time)
        meeting = planner.report().meeting
        if meeting is not None:
            judged.append((time, meeting.anchor, planner.decisions().anchor))
            assert time >= meeting.start + GRACE - TOLERANCE
    assert [(anchor, after) for _, anchor, after in judged] == [(1, 2), (2, 3), (3, 3)]
    assert "meeting of particles 3: present, anchor now 3" not in planner.log  # long ago
    assert planner.decisions().anchor == planner.decisions().track == 3
    assert planner.report().pending is None  # the last meeting is not started again
    assert time - judged[-1][0] > GRACE  # ... for longer than a grace period


# -- (d2) meetings under the grace period -------------------------------------------------------


def until_pending(planners: list[RobotPlanner], time: float, where=None, caps=None) -> float:
    """Step the robots apart (hearing nobody; robot i at ``where[i](planner)`` if given, else
    on its particle; ``caps[i]`` its speed cap) until a meeting is pending; its start."""
    for _ in range(80):
        time += STEP
        for i, planner in enumerate(planners):
            position = None if where is None or where[i] is None else where[i](planner)
            apart_step(planner, time, position=position,
                       speed_cap=None if caps is None else caps[i])
        pendings = {planner.report().pending for planner in planners}
        if pendings != {None}:
            assert len(pendings) == 1  # every robot starts the same meeting at the same step
            (pending,) = pendings
            assert pending is not None and pending.start == time
            return time
    raise AssertionError("no meeting started")


def test_a_robot_behind_its_particle_at_the_start_that_reaches_it_is_not_judged_absent():
    """A nominal robot 4 m behind its particle when the meeting starts (beyond the presence
    distance) walks onto it within the grace period; the two robots then come within range and
    the whole team is in contact: the meeting ends as a reunion with everyone present, and the
    anchor never advances. Judged at once (grace 0) the same robot is absent and the anchor
    moves on at the start: the grace is what saves the lagging robot."""
    def behind(planner: RobotPlanner) -> np.ndarray:
        return away_from(planner, 4.0)

    instant = connected_team(APART_START, dataclasses.replace(RENDEZVOUS_SOON,
                                                              meeting_grace=0.0))
    at_once = to_the_meeting(instant)
    apart_step(instant[0], at_once)
    apart_step(instant[1], at_once, position=behind(instant[1]))
    assert "meeting of particles 1: absent, anchor now 2" in instant[1].log
    assert instant[1].decisions().anchor == 2

    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    start = time = to_the_meeting([first, second])
    offset = 4.0
    reached = None
    while offset > 0.0:  # second walks 0.5 m a step onto its particle; nobody heard
        here, _ = apart_step(first, time)
        assert here.present
        there, _ = apart_step(second, time, position=away_from(second, offset))
        assert there.present == (offset <= CONFIG.presence_distance)
        if there.present and reached is None:
            reached = time
        for planner in (first, second):
            assert planner.decisions().anchor == 1 and planner.report().meeting is None
            assert planner.report().pending == Meeting(0.0, 1, start)
        offset -= 0.5
        time += STEP
    assert reached is not None and in_grace(time, start)
    mine = first.observe(observation(time, first.tracked_particle()))
    theirs = second.observe(observation(time, second.tracked_particle()))
    assert np.linalg.norm(mine.pose[:2] - theirs.pose[:2]) <= CONFIG.communication_range
    first.act([theirs])
    second.act([mine])
    for planner in (first, second):
        assert planner.connected and planner.decisions().anchor == 1
        assert planner.report().meeting == Meeting(0.0, 1, start, frozenset({1, 2}))
        assert planner.report().pending is None
        assert not any("absent" in entry for entry in planner.log)


def test_a_robot_at_its_particle_once_in_the_grace_stays_present():
    """A robot on its particle at one step of the grace and off it (beyond the presence
    distance) at every other says present from that step to the end of the grace, and judges
    itself present; before it reached the particle its message said absent."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    start = time = to_the_meeting([first, second])
    visit = start + 2.0
    said = []
    while True:
        apart_step(first, time)
        off = 0.0 if time == visit else 2.0 * CONFIG.presence_distance
        message, _ = apart_step(second, time, position=away_from(second, off))
        said.append((time, message.present))
        if not in_grace(time, start):
            break
        time += STEP
    assert all(present == (when >= visit) for when, present in said)
    assert "meeting of particles 1: present, anchor now 2" in second.log
    assert second.report().meeting == Meeting(0.0, 1, start, frozenset({2}))


def test_a_failed_robot_is_judged_absent_and_both_advance_at_the_same_step():
    """Robot 2 fails (1 m/s) before the meeting and tracks its slower particle: its message
    never says present, so at the anchor-1 meeting it is judged absent, by itself and by robot
    1, and both anchors move to 2 at the same step, the grace period after the start."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    for planner in (first, second):  # apart first: a cap at this step would be a connected
        apart_step(planner, STEP)    # failure, known to robot 2 alone (see the report)
    start = until_pending([first, second], STEP, caps=[None, 1.0])
    assert second.decisions().track == 2 and first.decisions().track == 1
    time = start + STEP
    anchors = []
    while True:
        apart_step(first, time)
        message, _ = apart_step(second, time, speed_cap=1.0)
        assert not message.present
        anchors.append((time, first.decisions().anchor, second.decisions().anchor))
        if not in_grace(time, start):
            break
        time += STEP
    assert all(entry[1:] == (1, 1) for entry in anchors[:-1])
    assert anchors[-1][1:] == (2, 2) and anchors[-1][0] >= start + GRACE - TOLERANCE
    assert first.report().meeting == Meeting(0.0, 1, start, frozenset({1}))
    assert second.report().meeting == Meeting(0.0, 1, start, frozenset())
    assert "meeting of particles 1: absent, anchor now 2" in second.log
    assert second.decisions().track == 2


def catch_up(planner: RobotPlanner, positions: np.ndarray, before: int, after: int) -> float:
    """The longest any robot needs from its ``before`` particle to its ``after`` one at the
    ``before`` particle speed, from the particles ``positions`` the meeting was judged on."""
    speeds = planner.config.particle_speed_factor * np.asarray(planner.epistemic.speeds)
    gaps = np.linalg.norm(positions[:, before - 1] - positions[:, after - 1], axis=1)
    return float((gaps / speeds[:, before - 1]).max())


@pytest.mark.parametrize("grace", [1.0, GRACE])
def test_after_an_advance_no_meeting_starts_before_the_robots_can_catch_up(grace):
    """After an advance the next anchor particles are within the meeting distance at once, but
    the robots need time to get from their old particles to the new ones, so the pending
    meeting for the new anchor appears only at the first step from the judging step plus that
    catch-up time (checked over ``report().pending`` step by step). A 1 s grace leaves the
    particles further apart when the meeting is judged, so the catch-up spans several steps;
    the default 8 s grace is checked too."""
    config = dataclasses.replace(RENDEZVOUS_SOON, meeting_grace=grace)
    first, second = connected_team(APART_START, config)
    start = until_pending([first, second], 0.0)
    time, judged, earliest, waited = start, None, None, []
    while time < start + grace + 20.0:
        time += STEP
        positions = first.particles.positions.copy()  # what the step's meeting is judged on
        for planner in (first, second):
            apart_step(planner, time, position=away_from(planner, 0.0) if planner is first
                       else away_from(planner, 2.0 * CONFIG.presence_distance))
        report = first.report()
        if judged is None and report.meeting is not None:
            assert report.meeting.anchor == 1 and report.anchor == 2
            judged = time
            earliest = time + catch_up(first, positions, 1, 2)
            continue
        if judged is None:
            continue
        if report.pending is not None:
            assert report.pending.anchor == 2 and report.pending.start == time
            break
        assert time < earliest - TOLERANCE, "a meeting could have started by now"
        beliefs = first.particles.common_beliefs(2)
        waited.append(float(np.linalg.norm(beliefs[0] - beliefs[1])))
    assert judged is not None and earliest is not None
    assert earliest > judged  # the catch-up takes time
    assert report.pending is not None and time >= earliest - TOLERANCE
    assert time - earliest < STEP  # ... and the meeting starts as soon as it allows
    assert waited and max(waited) <= config.meeting_distance  # the rule held it back


def test_anchors_change_only_by_an_advance_or_a_reset():
    """Over a hand-driven run (apart, robot 2 off its particle, a failure, two meetings it
    misses, a whole-team contact, apart again) every change of ``decisions().anchor`` is at a
    step where the robot judged a meeting with someone absent (the anchor increases) or was in
    whole-team contact (the anchor resets to 1), and there are both kinds."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    planners = (first, second)
    anchors = {planner.robot: planner.decisions().anchor for planner in planners}
    changes = {"advance": 0, "reset": 0}
    contact_at = 24.0
    time = 0.0
    while time < 30.0:
        time += STEP
        cap = 1.0 if time >= 15.0 else None
        if time == contact_at:  # everyone hears everyone
            messages = [first.observe(observation(time, first.tracked_particle())),
                        second.observe(observation(time, first.tracked_particle()
                                                   + np.array([1.0, 0.0]), cap or 2.0))]
            for planner in planners:
                planner.act([m for m in messages if m.sender != planner.robot])
        else:
            apart_step(first, time)
            apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance),
                       speed_cap=cap)
        for planner in planners:
            anchor = planner.decisions().anchor
            if anchor == anchors[planner.robot]:
                continue
            meeting = planner.report().meeting
            absent = meeting is not None and meeting.present != frozenset({1, 2})
            if absent and not planner.connected:
                assert anchor > anchors[planner.robot]
                changes["advance"] += 1
            else:
                assert time == contact_at and planner.connected and anchor == 1, (
                    f"A{planner.robot}'s anchor changed at {time} s without an advance or reset")
                changes["reset"] += 1
            anchors[planner.robot] = anchor
    assert changes["advance"] >= 4 and changes["reset"] == 2  # both robots, both kinds


def test_the_report_names_the_pending_meeting_the_judged_one_and_the_contact():
    """``report()``: the contact time is that of the last whole-team contact (0 at the start,
    the reunion's step after one, kept while apart); while a meeting is in its grace period it
    is ``pending`` with its start and nobody counted yet; at the judging step it is
    ``meeting``, with who was counted present, and no longer pending; track and anchor are
    the decisions'; the own particles are the robot's row of the particles."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    report = first.report()
    assert (report.robot, report.time, report.contact) == (1, 0.0, 0.0)
    assert report.meeting is None and report.pending is None
    np.testing.assert_array_equal(report.own_particles, first.particles.positions[0])
    start = time = to_the_meeting([first, second])
    while in_grace(time, start):
        apart_step(first, time)
        apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
        report = first.report()
        assert report.time == time and report.contact == 0.0
        assert report.pending == Meeting(0.0, 1, start, frozenset())
        assert report.meeting is None
        time += STEP
    apart_step(first, time)
    apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
    report = first.report()
    assert report.meeting == Meeting(0.0, 1, start, frozenset({1}))
    assert report.pending is None
    assert (report.track, report.anchor) == (first.decisions().track, 2)
    apart_step(first, time + STEP)
    assert first.report().meeting is None  # the meeting of this step only
    reunion = time + 2 * STEP
    for _ in range(2):  # two steps in contact: the contact is the latest
        messages = [first.observe(observation(reunion, first.tracked_particle())),
                    second.observe(observation(reunion, first.tracked_particle()
                                               + np.array([1.0, 0.0])))]
        for planner in (first, second):
            planner.act([m for m in messages if m.sender != planner.robot])
        assert first.report().contact == reunion and first.report().anchor == 1
        reunion += STEP
    last = reunion - STEP
    apart_step(first, reunion)
    report = first.report()
    assert report.contact == last and report.time == reunion
    np.testing.assert_array_equal(report.own_particles, first.particles.positions[0])


def test_a_robot_that_fails_in_the_grace_is_not_present_any_more():
    """Three robots, robots 1 and 2 in a group on their particles when the meeting starts;
    robot 2 fails (1 m/s) at the fourth step and tracks its slower particle. It is no longer
    at its anchor particle, so its message should stop saying present, and robot 1 should
    judge the meeting (robot 2 and 3 absent) without an error."""
    config = TeamConfig(robots=3, rendezvous_threshold=STEP)  # particles seek each other at once
    first, second, third = connected_team([[5.0, 10.0], [6.0, 10.0], [7.0, 10.0]], config)
    start = time = STEP
    while True:
        cap = 1.0 if time >= start + 3 * STEP else CONFIG.max_speed
        mine = first.observe(observation(time, first.tracked_particle()))
        theirs = second.observe(observation(time, second.tracked_particle(), cap))
        if second.decisions().track != 1:
            assert not theirs.present
        first.act([theirs])
        second.act([mine])
        apart_step(third, time)
        if not in_grace(time, start):
            break
        time += STEP
    assert first.decisions().anchor == 2


# -- (e) task detours ---------------------------------------------------------------------------


def test_a_task_seen_apart_is_a_detour_until_it_is_done():
    """A robot apart that sees a task leaves its particle for it (it steers to the task and
    ``detouring`` is True); once it stands within the completion radius the task is done, in
    its message too, and it goes back to its particle."""
    planner = connected_team(APART_START)[0]
    apart_step(planner, 0.25)
    assert not planner.detouring
    task = SeenTask(7, (6.0, 14.0))  # straight ahead to the left of a robot heading east
    message, command = apart_step(planner, 0.5, position=(6.0, 10.0), tasks=(task,))
    assert message.tasks == (task,) and 7 not in message.done
    assert planner.detouring
    assert np.array_equal(planner.target, task.position)
    assert command.turn_rate > 0.0  # it turns left, toward the task
    message, _ = apart_step(planner, 0.75, position=(6.0, 12.0))
    assert planner.detouring and np.array_equal(planner.target, task.position)
    near = (6.0, 14.0 - 0.9 * CONFIG.task_completion_radius)
    message, _ = apart_step(planner, 1.0, position=near)
    assert 7 in message.done and 7 in planner.done
    assert not planner.detouring
    assert np.array_equal(planner.target, planner.tracked_particle())


def test_a_task_a_teammate_reports_done_is_no_detour():
    """A task the robot knows from a teammate's message as done is not queued: tasks done are
    shared, so two robots do not both go for it."""
    first, second = connected_team(APART_START, TeamConfig(robots=2))
    task = SeenTask(3, (6.0, 14.0))
    mine = first.observe(observation(0.25, APART_START[0], tasks=(task,)))
    theirs = dataclasses.replace(second.observe(observation(0.25, APART_START[1])),
                                 done=frozenset({3}))
    first.act([theirs])
    assert 3 in first.done and first.connected
    apart_step(first, 0.5)
    assert mine.tasks == (task,) and not first.detouring


def test_act_twice_in_one_step_is_an_error_naming_the_robot():
    """A second act without an observe would advance the particles again and part this robot's
    copy from its teammates': it is refused, and the next observe opens the next step."""
    first = connected_team(APART_START)[0]
    mine = first.observe(observation(STEP, first.tracked_particle()))
    first.act([])
    with pytest.raises(Exception, match="robot A1: act twice in one step"):
        first.act([])
    first.observe(observation(2 * STEP, first.tracked_particle()))
    first.act([])
    assert mine.sender == 1


def test_anchor_particles_wait_for_their_robots_through_the_grace_while_the_others_go_on():
    """From the step a meeting starts until it is judged, the anchor particles of every robot
    stand still (a robot behind its particle catches up at the meeting place), the particles
    of the other behaviours keep moving, and both robots hold alike; once the meeting is
    judged (the teammate absent, so the anchor advances) the particles move again."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    start = time = to_the_meeting([first, second])
    apart_step(first, time)
    apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
    held = first.particles.positions.copy()
    time += STEP
    while in_grace(time, start):
        apart_step(first, time)
        apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
        now = first.particles.positions
        assert np.array_equal(now[:, 0], held[:, 0])  # the anchor particles wait
        assert not np.array_equal(now[:, 1:], held[:, 1:])  # the others go on
        assert np.array_equal(now, second.particles.positions)
        held = now.copy()
        time += STEP
    apart_step(first, time)
    apart_step(second, time, position=away_from(second, 2.0 * CONFIG.presence_distance))
    assert first.decisions().anchor == 2
    moved = first.particles.positions
    apart_step(first, time + STEP)
    assert not np.array_equal(first.particles.positions[:, 0], moved[:, 0])


def test_a_reunion_out_of_any_grace_is_no_meeting_before_tau():
    """Robots that come into range before tau reunite without a meeting: the particles do not
    seek each other yet, so no meeting is reported (chance encounters are not rendezvous)."""
    first, second = connected_team(APART_START)  # tau 40 s
    time = STEP
    for _ in range(4):
        for planner in (first, second):
            apart_step(planner, time)
        time += STEP
    mine = first.observe(observation(time, first.tracked_particle()))
    theirs = second.observe(observation(time, [first.tracked_particle()[0] + 5.0, 10.0]))
    first.act([theirs])
    second.act([mine])
    assert first.connected and first.report().meeting is None


def test_a_failure_at_the_step_the_team_parts_is_a_failure_apart_and_keeps_the_consensus():
    """Robot 2's cap drops to 1 m/s at the very step nobody hears anybody: its observe still
    sees a connected team, but the failure enters its model only in act, as a failure apart,
    so it tracks its second particle while every copy of the particles (its own and robot
    1's, which knows nothing of the failure) stays the same to the last bit."""
    first, second = connected_team(APART_START)
    time = STEP
    apart_step(first, time)
    apart_step(second, time, speed_cap=1.0)
    assert second.decisions().track == 2 and first.decisions().track == 1
    assert "failure apart: tracks particle 2" in second.log
    for _ in range(8):
        time += STEP
        apart_step(first, time)
        apart_step(second, time)
        assert np.array_equal(first.particles.positions, second.particles.positions)
