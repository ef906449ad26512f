"""Property-based verification of consensus strategies: Hypothesis strategies for teams and
event timelines, and the properties the paper's strategy must satisfy, as functions that return
what they found wrong (an empty list when nothing is). They need the ``testing`` extra
(``pip install 'epiplan[testing]'``, which installs Hypothesis).

A timeline is drawn one event at a time while a team runs it, so every drawn event can happen
where it stands (separations while connected, meetings and communications while apart), and it
shrinks to a short counterexample when a property fails.

>>> from hypothesis import given, settings
>>> @settings(max_examples=5, database=None)
... @given(runs(max_robots=3, max_behaviours=3, max_events=6))
... def consensus_holds(run):
...     assert all(not consensus_violations(team) for team in run.teams)
>>> consensus_holds()
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from del_core import (
    CommonKnowledge,
    Knows,
    bisimilar_models,
    is_kd45,
    is_s5,
)
from epiplan.epistemic.depth import contraction_levels, model_depth
from epiplan.epistemic.names import PAPER_SPEEDS
from epiplan.epistemic.strategy import PAPER_STRATEGY, Strategy
from epiplan.epistemic.team import (
    Communication,
    Failure,
    Meeting,
    Parting,
    Reunion,
    Separation,
    Team,
    TimelineEvent,
)
from epiplan.extras import require

require("hypothesis", "testing", "epiplan.testing")

from hypothesis import strategies as st  # noqa: E402

__all__ = [
    "Run", "runs", "speed_lists",
    "consensus_violations", "frame_violations", "privacy_violations", "exact_robots",
    "group_knowledge_violations", "rendezvous_violations",
]


@dataclass(frozen=True, eq=False)
class Run:
    """A timeline and the team after each of its events (``teams[k]`` after ``events[k]``;
    ``start`` before any)."""

    start: Team
    events: tuple[TimelineEvent, ...]
    teams: tuple[Team, ...]

    def __repr__(self) -> str:
        return (f"Run({self.start.shape.n_robots} robots, speeds "
                f"{self.start.states[0].speeds[0]}, events=[{', '.join(map(str, self.events))}])")


def speed_lists(max_behaviours: int = 3) -> st.SearchStrategy[tuple[float, ...]]:
    """Behaviour speeds, fastest first: 2 m/s halved at each step (the paper's 2, 1, 0.5)."""
    return st.integers(2, max_behaviours).map(
        lambda n: tuple(PAPER_SPEEDS[0] / 2 ** k for k in range(n)))


def _event(draw: st.DrawFn, team: Team, communications: bool) -> TimelineEvent:
    robots = list(team.shape.robots)
    speeds = team.states[0].speeds[0]
    failure = st.builds(Failure, st.sampled_from(robots), st.sampled_from(speeds[1:]))
    if team.connected:
        return draw(st.one_of(st.just(Separation()), failure))
    options = [failure,
               st.builds(Meeting, st.frozensets(st.sampled_from(robots),
                                                max_size=len(robots) - 1)),
               st.just(Meeting()), st.just(Meeting()), st.just(Reunion())]
    alone = [j for j in robots if not team.group_of(j)]
    if communications and len(alone) >= 2 and len(robots) > 2:
        options.append(st.builds(Communication, st.frozensets(
            st.sampled_from(alone), min_size=2, max_size=min(len(alone), len(robots) - 1))))
    if team.groups:
        options += [st.sampled_from([Communication(g) for g in team.groups]),
                    st.sampled_from([Parting(g) for g in team.groups])]
    return draw(st.one_of(options))


@st.composite
def runs(draw: st.DrawFn, *, min_robots: int = 2, max_robots: int = 6,
         max_behaviours: int = 4, max_events: int = 12, communications: bool = True,
         strategy: Strategy = PAPER_STRATEGY) -> Run:
    """A team of ``min_robots``..``max_robots`` robots with 2..``max_behaviours`` behaviours
    under ``strategy`` (a model has up to behaviours ** robots worlds: keep both small where
    many examples must run), and a timeline of up to ``max_events`` events that starts with the
    separation (failures of any robots at any time, any number of times; meetings with anyone
    absent; with ``communications``, groups that connect, share, see their members' failures
    and part; reunions), run event by event."""
    n_robots = draw(st.integers(min_robots, max_robots))
    start = Team.start(n_robots, draw(speed_lists(max_behaviours)), strategy)
    team = start.apply(Separation())
    events: list[TimelineEvent] = [Separation()]
    teams = [team]
    for _ in range(draw(st.integers(0, max_events - 1))):
        event = _event(draw, team, communications)
        team = team.apply(event)
        events.append(event)
        teams.append(team)
    return Run(start, tuple(events), tuple(teams))


def consensus_violations(team: Team) -> list[str]:
    """Consensus: every robot knows the same anchor index as the truth, its common belief set is
    its particles of that index, and the anchor is common knowledge in every robot's model."""
    found = []
    anchor = team.true_anchor()
    everyone = team.shape.agents
    for state in team.states:
        decisions = state.decisions()
        if decisions.anchor != anchor:
            found.append(f"{state.name} knows anchor {decisions.anchor}, the truth is {anchor}")
            continue
        if decisions.common_belief_set != team.shape.common_belief_set(state.robot, anchor):
            found.append(f"{state.name}'s common belief set is {decisions.common_belief_set}")
        if not state.holds(CommonKnowledge(everyone, team.shape.anchored_on(anchor))):
            found.append(f"the anchor {anchor} is not common knowledge in {state.name}'s model")
    return found


def frame_violations(team: Team) -> list[str]:
    """Knowledge S5 and belief KD45 in every robot's model and the observer's, where the
    strategy keeps whole models (bounded models keep no frame property: see
    :mod:`epiplan.epistemic.depth`; nothing is checked then)."""
    if model_depth(team.shape, team.strategy) is not None:
        return []
    found = []
    for name, model in [(s.name, s.model) for s in team.states] + [("observer", team.observer)]:
        if not is_s5(model):
            found.append(f"{name}'s knowledge is not S5")
        if not is_kd45(model):
            found.append(f"{name}'s belief is not KD45")
    return found


def privacy_violations(team: Team, robots: Iterable[int] | None = None) -> list[str]:
    """Each robot's model (of ``robots``, every robot by default) is bisimilar to the observer
    model re-pointed at the robot's knowledge cell of the true world: it holds exactly what
    that robot can know, nothing of the truth beyond (where the strategy keeps bounded models:
    alike for every formula along the robot's decision levels, what its decisions read)."""
    chosen = team.shape.robots if robots is None else robots
    found = []
    for j in chosen:
        levels = contraction_levels(team.shape, team.strategy, j)
        depth = None if levels is None else len(levels)
        if not bisimilar_models(team.state(j).model, team.observer_view(j), depth=depth,
                                agents=levels):
            found.append(f"{team.state(j).name}'s model is not the observer's seen from it")
    return found


def exact_robots(run: Run, upto: int) -> frozenset[int]:
    """The robots whose models are exact after event ``upto`` of ``run``: since the team was
    last connected, they took part in every communication (a communication is invisible to the
    others, whose models then miss what the members learnt; a reunion makes everyone exact)."""
    exact = frozenset(run.start.shape.robots)
    for event, team in zip(run.events[:upto + 1], run.teams[:upto + 1], strict=True):
        if team.connected:
            exact = frozenset(team.shape.robots)
        elif isinstance(event, Communication):
            exact &= event.group
    return exact


def group_knowledge_violations(team: Team, group: Sequence[int]) -> list[str]:
    """After a communication in ``group``: each member knows every member's tracked particle,
    and that is common knowledge in the group (where the strategy keeps bounded models, which
    hold each robot's own knowledge and its teammates' one level down: each member knows that
    every other member knows it)."""
    tracks = team.true_tracks()
    names = tuple(team.shape.robot(j) for j in group)
    bounded = model_depth(team.shape, team.strategy) is not None
    found = []
    for m in group:
        state = team.state(m)
        facts = [team.shape.track(k, tracks[k], owner=m) for k in group]
        for fact in facts:
            if not state.holds(Knows(state.name, fact)):
                found.append(f"{state.name} does not know {fact}")
        if bounded:
            shared = [Knows(state.name, Knows(other, fact)) for fact in facts
                      for other in names if other != state.name]
        else:
            shared = [CommonKnowledge(names, fact) for fact in facts]
        if not all(state.holds(formula) for formula in shared):
            found.append(f"the members' particles are not common knowledge in {set(names)} "
                         f"in {state.name}'s model")
    return found


def rendezvous_violations(run: Run) -> list[str]:
    """Rendezvous: once the last disturbance of a period apart is over (a failure, or a meeting
    someone missed), Nb - b0 + 1 meetings with everyone at their particles (b0 the anchor
    then) contain one where the whole team is present, which reunites it."""
    found = []
    needed = None
    held = 0
    previous = run.start
    for event, team in zip(run.events, run.teams, strict=True):
        disturbed = isinstance(event, Failure) or (isinstance(event, Meeting) and event.absent)
        if isinstance(event, Separation) or (disturbed and not team.connected):
            needed, held = team.shape.n_behaviours - team.true_anchor() + 1, 0
        elif isinstance(event, Meeting) and not event.absent and not previous.connected:
            held += 1
            if needed is not None and not team.connected and held >= needed:
                found.append(f"{held} full meetings after the last disturbance did not reunite "
                             f"the team ({needed} should)")
        if team.connected:
            needed = None
        previous = team
    return found
