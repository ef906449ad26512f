"""RobotPlanner's two phases, driven by hand: hand-built observations in, its messages out,
hand-picked inboxes in, commands out, with no simulator. Failures, the order of the phases, the
connected start, meetings of the anchor particles and task detours."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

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


def test_anchor_particles_meeting_with_a_teammate_absent_advance_the_anchor():
    """When the anchor particles meet and a teammate is not heard there (it is away from its
    particle), a_0 then a_1: every robot moves on to the next particles, the present one and
    the absent one alike, so their common belief stays the same."""
    first, second = connected_team(APART_START, RENDEZVOUS_SOON)
    time = to_the_meeting([first, second])
    here, _ = apart_step(first, time)
    away = second.tracked_particle() + np.array([0.0, 2.0 * CONFIG.presence_distance])
    absent, _ = apart_step(second, time, position=away)
    assert here.present and not absent.present
    assert first.decisions().anchor == second.decisions().anchor == 2
    assert first.decisions().track == second.decisions().track == 2
    assert "meeting of particles 1: present, anchor now 2" in first.log
    assert "meeting of particles 1: absent, anchor now 2" in second.log
    assert first.decisions().common_belief_set == ("p11_2", "p12_2")


def test_anchor_particles_meeting_with_everyone_present_keep_the_anchor():
    """The same meeting with every robot on its particle: they are then within range, hear
    each other (every teammate's message says present) and reunite, so the anchor stays at
    the first particles and no a_1 is applied."""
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


@pytest.mark.parametrize("teammate_present", [True, False])
def test_a_heard_teammate_is_not_the_whole_team_at_a_meeting(teammate_present):
    """Three robots: at a meeting robot 1 hears robot 2 (its message saying present or not)
    but not robot 3, so someone is missing either way and the anchor advances: a teammate's
    word that it is present does not make a part of the team the whole of it."""
    config = TeamConfig(robots=3)
    planners = connected_team([[5.0, 10.0], [6.0, 10.0], [7.0, 10.0]], config)
    first, second = planners[:2]
    mine = first.observe(observation(0.25, first.tracked_particle()))
    theirs = second.observe(observation(0.25, second.tracked_particle()))
    assert mine.present and theirs.present
    first.act([dataclasses.replace(theirs, present=teammate_present)])
    assert "communication with A2" in first.log
    assert "meeting of particles 1: present, anchor now 2" in first.log
    assert first.decisions().anchor == first.decisions().track == 2
    assert first.decisions().believed == {2: 2, 3: 2}


def test_meetings_at_the_last_particles_keep_the_anchor():
    """Particles left close together meet at every anchor in turn, one meeting per step; at
    the last particles a meeting someone misses changes nothing: there is no particle left to
    advance to, so the anchor stays at the last one."""
    planner = connected_team(CLOSE_START)[0]
    anchors = []
    for step in range(1, 5):
        apart_step(planner, 0.25 * step)
        anchors.append(planner.decisions().anchor)
    assert anchors == [2, 3, 3, 3]
    assert planner.decisions().track == 3
    apart_step(planner, 1.25)  # once per anchor and contact: the last meeting is not repeated
    assert not any("meeting" in entry for entry in planner.log)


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
