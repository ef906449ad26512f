"""The paper's epistemic layer: belief and empathy particles, the common belief set and the
consensus strategy, as del_core models and event models, driven by abstract events (no
geometry). See :mod:`epiplan.epistemic.state` for one robot and :mod:`epiplan.epistemic.team`
for a team run through a timeline.
"""

from epiplan.epistemic.events import (
    advance_event,
    communication_event,
    failure_event,
    meeting_event,
    reset_event,
)
from epiplan.epistemic.names import PAPER_SPEEDS, TeamShape
from epiplan.epistemic.state import EpistemicState, initial_model
from epiplan.epistemic.strategy import PAPER_STRATEGY, Decisions, PaperStrategy, Strategy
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

__all__ = [
    "PAPER_SPEEDS", "PAPER_STRATEGY", "Communication", "Decisions", "EpistemicState", "Failure",
    "Meeting", "PaperStrategy", "Parting", "Reunion", "Separation", "Strategy", "Team", "TeamShape",
    "TimelineEvent", "advance_event", "communication_event", "failure_event", "initial_model",
    "meeting_event", "reset_event",
]
