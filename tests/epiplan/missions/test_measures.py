"""RendezvousMeasures on hand-made traces: plain numpy poses and Report/Meeting values, no
simulator. Each test feeds a few steps and checks one measure of the module docstring."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from epiplan.contract import Meeting, Report
from epiplan.missions.measures import ATTENDANCE_DISTANCE, MEASURES, RendezvousMeasures

NOMINAL = 2.0
GRACE = 8.0
CAPS = np.array([NOMINAL, NOMINAL])
OWN = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])  # p_ii,b for b = 1, 2, 3


def poses(*positions) -> np.ndarray:
    """True poses (N, 3) at ``positions`` (x, y), heading 0."""
    return np.array([[x, y, 0.0] for x, y in positions])


def report(robot: int, time: float, anchor: int = 1, *, track: int | None = None,
           contact: float = 0.0, own: np.ndarray = OWN, meeting: Meeting | None = None,
           pending: Meeting | None = None) -> Report:
    return Report(robot, time, anchor if track is None else track, anchor, contact, own,
                  meeting, pending)


def measures(grace: float = GRACE) -> RendezvousMeasures:
    return RendezvousMeasures(robots=2, nominal_speed=NOMINAL, grace=grace)


def test_a_meeting_reported_over_several_steps_and_by_both_robots_counts_once():
    """Pending at three steps, judged by both robots at the same step and seen again: one
    meeting (a distinct (contact, anchor) pair)."""
    m = measures()
    pending = Meeting(0.0, 1, 1.0)
    judged = Meeting(0.0, 1, 1.0, frozenset({1, 2}))
    at = poses((0.0, 0.0), (0.0, 0.0))
    for time in (1.0, 2.0, 3.0):
        m.step(time, at, CAPS, False, [report(1, time, pending=pending),
                                       report(2, time, pending=pending)])
    m.step(9.0, at, CAPS, True, [report(1, 9.0, meeting=judged), report(2, 9.0, meeting=judged)])
    m.step(9.25, at, CAPS, True, [report(1, 9.25, meeting=judged), report(2, 9.25)])
    values = m.values()
    assert values["meetings"] == 1 and values["meetings_attended"] == 1
    assert set(values) == set(MEASURES)


def test_a_pending_meeting_never_judged_is_not_counted():
    """A meeting pending for a while whose grace never ends (the mission stops) is no
    meeting, however well attended."""
    m = measures()
    pending = Meeting(0.0, 1, 1.0)
    for time in (1.0, 2.0):
        m.step(time, poses((0.0, 0.0), (0.0, 0.0)), CAPS, False,
               [report(1, time, pending=pending), report(2, time, pending=pending)])
    assert m.values()["meetings"] == 0 and m.values()["meetings_attended"] == 0


def attendance(second: list[tuple[float, tuple[float, float], float]],
               caps=CAPS) -> dict[str, float | int]:
    """A meeting of anchor 1 starting at 1 s, judged at 9 s (grace 8 s); robot 1 always on its
    particle (0, 0); robot 2 at ``(time, position, contact)`` steps (its particle is (0, 0)
    too), before the judging step."""
    m = measures()
    pending = Meeting(0.0, 1, 1.0)
    for time, position, contact in second:
        m.step(time, poses((0.0, 0.0), position), caps, False,
               [report(1, time, pending=pending),
                report(2, time, contact=contact,
                       pending=pending if contact == 0.0 else None)])
    judged = Meeting(0.0, 1, 1.0, frozenset({1}))
    m.step(20.0, poses((0.0, 0.0), (30.0, 0.0)), caps, False,
           [report(1, 20.0, 2, meeting=judged), report(2, 20.0, 2, meeting=judged)])
    return m.values()


def test_a_meeting_every_unfailed_robot_reached_in_the_grace_is_attended():
    """Robot 2 far at the start, within 2.5 m of its anchor particle at one step inside
    [start, start + grace] (at its very end), far again at the judging: attended."""
    values = attendance([(1.0, (6.0, 0.0), 0.0), (5.0, (4.0, 0.0), 0.0),
                         (9.0, (0.0, ATTENDANCE_DISTANCE), 0.0)])
    assert values["meetings"] == 1 and values["meetings_attended"] == 1


def test_a_robot_3_m_from_its_particle_throughout_did_not_attend():
    values = attendance([(time, (3.0, 0.0), 0.0) for time in (1.0, 3.0, 5.0, 7.0, 9.0)])
    assert values["meetings"] == 1 and values["meetings_attended"] == 0


def test_a_robot_close_only_after_the_grace_did_not_attend():
    values = attendance([(1.0, (6.0, 0.0), 0.0), (9.0, (6.0, 0.0), 0.0),
                         (9.25, (0.0, 0.0), 0.0), (12.0, (0.0, 0.0), 0.0)])
    assert values["meetings"] == 1 and values["meetings_attended"] == 0


def test_a_robot_close_only_after_a_reunion_did_not_attend():
    """Inside the grace, but its particles come from a new contact (3 s): the particle it
    stands on is no longer the meeting's, so it does not count."""
    values = attendance([(1.0, (6.0, 0.0), 0.0), (3.0, (0.0, 0.0), 3.0),
                         (5.0, (0.0, 0.0), 3.0)])
    assert values["meetings"] == 1 and values["meetings_attended"] == 0


def test_a_failed_robot_is_not_expected_at_a_meeting():
    """Robot 2 failed (cap below nominal) when the meeting started: the meeting is attended
    by robot 1 alone."""
    values = attendance([(time, (9.0, 0.0), 0.0) for time in (1.0, 5.0, 9.0)],
                        caps=np.array([NOMINAL, 1.0]))
    assert values["meetings"] == 1 and values["meetings_attended"] == 1


def advance(caps: np.ndarray, present: frozenset[int], jump: int = 1) -> dict:
    """Two steps apart at anchor 1, then a meeting robot 1 judges with ``present`` and the
    anchor at 1 + ``jump``, held for two more steps; the true caps ``caps``."""
    m = measures(0.0)
    at = poses((0.0, 0.0), (5.0, 0.0))
    for time in (1.0, 2.0):
        m.step(time, at, caps, False, [report(1, time), report(2, time)])
    met = Meeting(0.0, 1, 3.0, present)
    m.step(3.0, at, caps, False, [report(1, 3.0, 1 + jump, meeting=met),
                                  report(2, 3.0, 1 + jump, meeting=met)])
    for time in (4.0, 5.0):
        m.step(time, at, caps, False, [report(1, time, 1 + jump), report(2, time, 1 + jump)])
    return m.values()


def test_an_advance_by_two_anchors_in_one_step_counts_once():
    assert advance(CAPS, frozenset({1}), jump=2)["advances"] == 1


def test_an_advance_explained_by_a_failure_is_not_unfailed():
    """The absent robot (2) had failed in truth: an advance, but not one no failure
    explains."""
    values = advance(np.array([NOMINAL, 1.0]), frozenset({1}))
    assert values["advances"] == 1 and values["advances_unfailed"] == 0


def test_an_advance_whose_absent_robots_had_not_failed_is_unfailed():
    """Robot 2 absent but nominal; robot 1, present, had failed: that failure explains
    nothing, so the advance is one no failure explains."""
    values = advance(np.array([1.0, NOMINAL]), frozenset({1}))
    assert values["advances"] == 1 and values["advances_unfailed"] == 1


def separation(advance_during: bool) -> dict:
    """Connected, apart for three steps (the anchor 1 -> 2 at the second if
    ``advance_during``), connected again."""
    m = measures(0.0)
    at = poses((0.0, 0.0), (5.0, 0.0))
    m.step(0.0, at, CAPS, True, [report(1, 0.0), report(2, 0.0)])
    for time in (1.0, 2.0, 3.0):
        anchor = 2 if advance_during and time >= 2.0 else 1
        m.step(time, at, CAPS, False, [report(1, time, anchor), report(2, time, anchor)])
    m.step(4.0, at, CAPS, True, [report(1, 4.0, contact=4.0), report(2, 4.0, contact=4.0)])
    return m.values()


def test_a_separation_ended_after_an_advance_is_a_late_reunion():
    values = separation(advance_during=True)
    assert values["separations"] == 1 and values["reunions_late"] == 1
    assert values["advances"] == 1


def test_a_separation_without_an_advance_is_no_late_reunion():
    values = separation(advance_during=False)
    assert values["separations"] == 1 and values["reunions_late"] == 0
    assert values["advances"] == 0


def test_lag_p90_is_over_unfailed_robots_at_apart_steps():
    """Robot 1 nominal, 1..10 m behind its tracked particle at ten apart steps; robot 2
    failed, 100 m off; a connected step with robot 1 500 m off: the p90 is robot 1's apart
    lags only."""
    m = measures()
    caps = np.array([NOMINAL, 1.0])
    m.step(0.0, poses((500.0, 0.0), (100.0, 0.0)), caps, True, [report(1, 0.0), report(2, 0.0)])
    for lag in range(1, 11):
        time = float(lag)
        m.step(time, poses((0.0, float(lag)), (100.0, 0.0)), caps, False,
               [report(1, time), report(2, time)])
    assert m.values()["lag_p90"] == round(float(np.percentile(np.arange(1, 11), 90)), 3)


def test_lag_p90_measures_from_the_tracked_particle():
    """Robot 1 tracks particle 2 at (10, 0) while its anchor is 1, and stands 3 m from it;
    robot 2 is on its particle: lags 3 and 0, p90 2.7 (from the anchor particle it would be
    about 9.4)."""
    m = measures()
    m.step(1.0, poses((10.0, 3.0), (0.0, 0.0)), CAPS, False,
           [report(1, 1.0, 1, track=2), report(2, 1.0)])
    assert math.isclose(m.values()["lag_p90"], 2.7)


def test_lag_p90_is_nan_when_never_apart():
    m = measures()
    for time in (0.0, 1.0):
        m.step(time, poses((5.0, 0.0), (5.0, 0.0)), CAPS, True, [report(1, time), report(2, time)])
    values = m.values()
    assert math.isnan(values["lag_p90"]) and values["time_apart"] == 0.0
    assert values["separations"] == 0


def test_time_apart_is_the_share_of_steps_disconnected():
    m = measures()
    at = poses((0.0, 0.0), (0.0, 0.0))
    for time, connected in enumerate([True, False, False, True, False, True, True, True]):
        m.step(float(time), at, CAPS, connected, [report(1, time), report(2, time)])
    values = m.values()
    assert values["time_apart"] == 3 / 8
    assert values["separations"] == 2


STEPS = st.lists(st.tuples(
    st.booleans(),  # connected
    st.integers(0, 2),  # the anchor increases by this
    st.booleans(),  # robot 1 judges a meeting this step ...
    st.frozensets(st.integers(1, 2)),  # ... with these present
    st.booleans(),  # robot 2 failed
    st.floats(0.0, 5.0),  # robot 2's distance from its particle
), max_size=30)


@settings(max_examples=60, deadline=None)
@given(STEPS)
def test_counts_are_bounded_by_what_they_count(steps):
    """Over random traces: advances_unfailed <= advances, meetings_attended <= meetings,
    reunions_late <= separations, time_apart in [0, 1]."""
    m = measures(2.0)
    anchor, contact = 1, 0.0
    for k, (connected, jump, judges, present, failed, distance) in enumerate(steps):
        time = float(k)
        anchor = min(anchor + jump, 3)
        meeting = Meeting(contact, anchor, time, present) if judges else None
        caps = np.array([NOMINAL, 1.0 if failed else NOMINAL])
        m.step(time, poses((0.0, 0.0), (distance, 0.0)), caps, connected,
               [report(1, time, anchor, contact=contact, meeting=meeting),
                report(2, time, anchor, contact=contact, pending=meeting)])
        if connected:
            anchor, contact = 1, time
    values = m.values()
    assert 0 <= values["advances_unfailed"] <= values["advances"]
    assert 0 <= values["meetings_attended"] <= values["meetings"]
    assert 0 <= values["reunions_late"] <= values["separations"]
    assert 0.0 <= values["time_apart"] <= 1.0


def test_a_reunion_judged_at_once_counts_attendance_at_the_particle_it_was_about():
    """A meeting judged at the very step the team reunites (its particles reset at once) is
    attended by the robots within the attendance distance of the particle the report names,
    not of the reset particles: one robot 1 m off it attends, one 4 m off it does not."""
    everyone = frozenset({1, 2})
    near = Meeting(0.0, 1, 5.0, everyone, (1.0, 0.0))
    far = Meeting(0.0, 1, 5.0, everyone, (14.0, 0.0))
    m = measures()
    m.step(5.0, poses((0.0, 0.0), (10.0, 0.0)), CAPS, True,
           [report(1, 5.0, contact=5.0, meeting=near), report(2, 5.0, contact=5.0, meeting=far)])
    assert m.values()["meetings"] == 1 and m.values()["meetings_attended"] == 0
    m = measures()
    near_too = Meeting(0.0, 1, 5.0, everyone, (11.0, 0.0))
    m.step(5.0, poses((0.0, 0.0), (10.0, 0.0)), CAPS, True,
           [report(1, 5.0, contact=5.0, meeting=near),
            report(2, 5.0, contact=5.0, meeting=near_too)])
    assert m.values()["meetings_attended"] == 1
