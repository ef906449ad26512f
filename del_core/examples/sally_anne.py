"""The Sally-Anne false-belief test, as event models with factual change (after Bolander's
formulation in "Seeing is believing", 2014).

Sally puts a marble in the basket and leaves the room. While she is away, Anne moves the marble
from the basket to the box. Sally returns: where will she look for the marble? A reasoner who
passes the test answers "in the basket": Sally believes the marble is in the basket while it is
in the box, ``!t & B_S t`` (:func:`false_belief`).

Agents ``S`` (Sally) and ``A`` (Anne); atoms ``p`` (Sally is in the room) and ``t`` (the marble
is in the basket). The story is four updates of the one-world start model:

1. Sally puts the marble in the basket: public, ``t := true``;
2. Sally leaves: public, ``p := false``;
3. Anne moves the marble: events ``move`` (pre ``t``, ``t := false``; the actual one) and
   ``skip`` (nothing happens). Anne sees which; Sally, away, takes it that nothing happened
   (her relation sends both events to ``skip``), so her accessibility is a belief relation, not
   an equivalence;
4. Sally returns: public, ``p := true``.

The relations are the files of the spec (``sally_*.json``, ``anne_moves.json``): one relation
per agent, given as edges, which both ``K_`` and ``B_`` read. Passing ``sally_watches=True``
makes Sally see the move (her relation becomes the identity): then she has no false belief.

>>> final = final_model()
>>> final.world_names
('w.e.e.move.e', 'w.e.e.skip.e')
>>> [final.check(f) for f in ("!t", "B_S t", "B_A !t", "B_A B_S t", "B_S !t")]
[True, True, True, True, False]
>>> final.check(false_belief()), final_model(sally_watches=True).check(false_belief())
(True, False)
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

import numpy as np

from del_core.models.events import EventModel
from del_core.models.kripke import KripkeModel
from del_core.models.relations import SparseRelation
from del_core.semantics.update import product_update
from del_core.syntax.formula import And, Atom, Believes, Bottom, Formula, Not, Top

__all__ = [
    "SALLY",
    "ANNE",
    "AGENTS",
    "sally_in_room",
    "marble_in_basket",
    "false_belief",
    "initial_model",
    "sally_puts_marble",
    "sally_leaves",
    "anne_moves_marble",
    "sally_returns",
    "story",
    "models",
    "final_model",
]

SALLY = "S"
ANNE = "A"
AGENTS = (SALLY, ANNE)


def sally_in_room() -> Atom:
    """The atom ``p``: Sally is in the room."""
    return Atom("p")


def marble_in_basket() -> Atom:
    """The atom ``t``: the marble is in the basket (otherwise it is in the box)."""
    return Atom("t")


def false_belief() -> Formula:
    """Sally believes the marble is in the basket while it is not: ``!t & B_S t``.

    >>> str(false_belief())
    '!t & B_S t'
    """
    basket = marble_in_basket()
    return And((Not(basket), Believes(SALLY, basket)))


def _loop() -> SparseRelation:
    return SparseRelation.from_edges([(0, 0)], 1)


def initial_model() -> KripkeModel:
    """One world ``w``: Sally is in the room, the marble in nobody's basket yet.

    >>> initial_model().true_atoms(0)
    ('p',)
    """
    return KripkeModel(
        agents=AGENTS,
        world_names=("w",),
        atoms=("p",),
        valuation=np.array([[True]]),
        knowledge={SALLY: _loop(), ANNE: _loop()},
        designated=(0,),
    )


def _public_change(assignments: Mapping[str, Formula]) -> EventModel:
    """One event ``e`` everybody sees, with precondition true and the given assignments."""
    return EventModel(
        agents=AGENTS,
        event_names=("e",),
        preconditions=(Top(),),
        postconditions=(dict(assignments),),
        knowledge={SALLY: _loop(), ANNE: _loop()},
        designated=(0,),
    )


def sally_puts_marble() -> EventModel:
    """Sally puts the marble in the basket, everybody sees it: ``t := true``."""
    return _public_change({"t": Top()})


def sally_leaves() -> EventModel:
    """Sally leaves the room, everybody sees it: ``p := false``."""
    return _public_change({"p": Bottom()})


def anne_moves_marble(*, sally_watches: bool = False) -> EventModel:
    """Anne moves the marble from the basket to the box: event ``move`` (pre ``t``,
    ``t := false``, designated) beside ``skip``. Anne tells them apart; Sally, unless she
    watches, takes both for ``skip``.

    >>> anne_moves_marble().knowledge["S"].edges().tolist()
    [[0, 1], [1, 1]]
    """
    sally = [(0, 0), (1, 1)] if sally_watches else [(0, 1), (1, 1)]
    return EventModel(
        agents=AGENTS,
        event_names=("move", "skip"),
        preconditions=(marble_in_basket(), Top()),
        postconditions=({"t": Bottom()}, {}),
        knowledge={
            SALLY: SparseRelation.from_edges(sally, 2),
            ANNE: SparseRelation.from_edges([(0, 0), (1, 1)], 2),
        },
        designated=(0,),
    )


def sally_returns() -> EventModel:
    """Sally comes back, everybody sees it: ``p := true``."""
    return _public_change({"p": Top()})


def story(*, sally_watches: bool = False) -> tuple[EventModel, ...]:
    """The four event models of the story, in order."""
    return (sally_puts_marble(), sally_leaves(), anne_moves_marble(sally_watches=sally_watches),
            sally_returns())


def models(*, sally_watches: bool = False) -> Iterator[KripkeModel]:
    """The start model, then the model after each event of the story (five models).

    >>> [model.n_worlds for model in models()]
    [1, 1, 1, 2, 2]
    """
    model = initial_model()
    yield model
    for event_model in story(sally_watches=sally_watches):
        model = product_update(model, event_model)
        yield model


def final_model(*, sally_watches: bool = False) -> KripkeModel:
    """The model once Sally is back in the room."""
    *_, last = models(sally_watches=sally_watches)
    return last
