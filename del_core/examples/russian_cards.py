"""Russian cards: Alice and Bob tell each other their hands in public without Carol learning any
card.

Seven cards 0..6 are dealt: three to Alice, three to Bob, one to Carol; everyone sees only their
own hand and knows how many cards each player holds. Can Alice and Bob, by public announcements
that Carol hears, let each other know their hands while Carol learns nothing about whose any
card is? With the deal ``012|345|6`` Alice says "my hand is one of 012, 034, 056, 135, 246",
after which Bob knows her hand and Carol's ignorance is common knowledge; Bob answers "Carol
holds 6", after which Alice knows Bob's hand too.

The model: one world per deal (140 worlds, named ``012|345|6``: Alice's cards, Bob's, Carol's),
agents ``alice``, ``bob``, ``carol``, atoms ``has(alice,0)`` .. ``has(carol,6)``; each player's
knowledge is the partition of deals by their own hand. Other card counts are accepted: the
deal's hand sizes fix them.

The formulas:

- Alice's announcement of a set of hands: ``K_alice (has(alice,0) & has(alice,1) & has(alice,2)
  | ...)`` (:func:`alice_announces`; she announces what she knows);
- Bob knows Alice's hand: ``Kw_bob has(alice,0) & ... & Kw_bob has(alice,6)``
  (:func:`bob_knows_alice_hand`), likewise :func:`alice_knows_bob_hand`;
- Carol is ignorant: ``!K_carol has(alice,k) & !K_carol has(bob,k)`` for every card k
  (:func:`carol_ignorant`);
- an announcement is safe (:func:`is_safe`) when, after it, it is common knowledge among all
  three that Bob knows Alice's hand and Carol is ignorant:
  ``C_{alice,bob,carol} (bob knows & carol ignorant)``.

Of the announcements of five, six or seven hands that contain Alice's hand 012, exactly 102
are safe (:func:`safe_announcements`).

>>> model = initial_model()
>>> model.n_worlds, model.world_names[model.designated[0]]
(140, '012|345|6')
>>> after = announce(model, alice_announces(["012", "034", "056", "135", "246"]))
>>> after.n_worlds, after.check(bob_knows_alice_hand(7))
(20, True)
>>> after.check(CommonKnowledge(PLAYERS, carol_ignorant(7)))
True

As a knowledge structure (:func:`knowledge_structure`, the symbolic backend): the vocabulary is
the 21 atoms, the law says every card has one holder and every hand its size, and each player
observes their own ``has`` atoms.

>>> structure = knowledge_structure()
>>> structure.n_worlds, is_safe(CLASSIC_ANNOUNCEMENT, structure)
(140, True)
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from itertools import combinations
from typing import TYPE_CHECKING

import numpy as np

from del_core.errors import ModelError, UpdateError
from del_core.models.kripke import KripkeModel
from del_core.models.relations import Partition
from del_core.semantics.update import announce
from del_core.syntax.formula import (
    And,
    CommonKnowledge,
    Formula,
    Knows,
    KnowsWhether,
    Not,
    Or,
    Predicate,
)

if TYPE_CHECKING:
    from del_core.symbolic.structures import KnowledgeStructure

__all__ = [
    "ALICE",
    "BOB",
    "CAROL",
    "PLAYERS",
    "CLASSIC_DEAL",
    "CLASSIC_ANNOUNCEMENT",
    "Hand",
    "Deal",
    "has",
    "holds_hand",
    "deal_name",
    "all_deals",
    "initial_model",
    "alice_announces",
    "bob_announces_carol_card",
    "bob_knows_alice_hand",
    "alice_knows_bob_hand",
    "carol_ignorant",
    "safety",
    "is_safe",
    "candidate_announcements",
    "safe_announcements",
    "knowledge_structure",
]

ALICE = "alice"
"""The player who announces first."""
BOB = "bob"
"""The player who answers."""
CAROL = "carol"
"""The eavesdropper, who must learn nothing."""
PLAYERS = (ALICE, BOB, CAROL)

Hand = tuple[int, ...]
Deal = tuple[Hand, Hand, Hand]

#: The deal of the classic problem: Alice 012, Bob 345, Carol 6.
CLASSIC_DEAL: Deal = ((0, 1, 2), (3, 4, 5), (6,))
#: Alice's classic announcement for that deal.
CLASSIC_ANNOUNCEMENT: tuple[Hand, ...] = ((0, 1, 2), (0, 3, 4), (0, 5, 6), (1, 3, 5), (2, 4, 6))


def has(player: str, card: int) -> Predicate:
    """The atom ``has(player,card)``: the player holds the card.

    >>> has("alice", 3).key
    'has(alice,3)'
    """
    return Predicate("has", (player, str(card)))


def _hand(cards: Iterable[int] | str) -> Hand:
    """A hand as a sorted tuple of cards, from cards or a string of digits (``"012"``)."""
    try:
        hand = tuple(sorted(int(card) for card in cards))
    except (TypeError, ValueError):
        raise ModelError(f"russian cards: {cards!r} is not a hand of cards") from None
    if len(set(hand)) != len(hand) or any(card < 0 for card in hand):
        raise ModelError(f"russian cards: {cards!r} is not a hand of distinct cards")
    return hand


def _conjunction(parts: Sequence[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else And(tuple(parts))


def _disjunction(parts: Sequence[Formula]) -> Formula:
    return parts[0] if len(parts) == 1 else Or(tuple(parts))


def holds_hand(player: str, cards: Iterable[int] | str) -> Formula:
    """The player holds (at least) these cards: ``has(p,c1) & has(p,c2) & ...``.

    >>> str(holds_hand("alice", "012"))
    'has(alice, 0) & has(alice, 1) & has(alice, 2)'
    """
    return _conjunction([has(player, card) for card in _hand(cards)])


def _card_text(hand: Hand, n_cards: int) -> str:
    separator = "" if n_cards <= 10 else ","
    return separator.join(str(card) for card in hand)


def deal_name(deal: Deal) -> str:
    """The world name of a deal: the three hands separated by ``|`` (cards joined by commas
    when there are more than ten).

    >>> deal_name(((0, 1, 2), (3, 4, 5), (6,)))
    '012|345|6'
    """
    n_cards = sum(len(hand) for hand in deal)
    return "|".join(_card_text(hand, n_cards) for hand in deal)


def _check_deal(deal: Iterable[Iterable[int] | str]) -> Deal:
    hands = tuple(_hand(hand) for hand in deal)
    if len(hands) != 3:
        raise ModelError(f"russian cards: a deal has three hands (Alice, Bob, Carol), "
                         f"got {len(hands)}")
    cards = sorted(card for hand in hands for card in hand)
    if cards != list(range(len(cards))):
        raise ModelError(f"russian cards: the hands {deal!r} must share out the cards "
                         f"0..{len(cards) - 1}, each exactly once")
    return hands  # type: ignore[return-value]


def all_deals(sizes: tuple[int, int, int]) -> list[Deal]:
    """Every deal of ``sum(sizes)`` cards with these hand sizes, in lexicographic order.

    >>> len(all_deals((3, 3, 1))), all_deals((1, 1, 1))[:2]
    (140, [((0,), (1,), (2,)), ((0,), (2,), (1,))])
    """
    n_alice, n_bob, _ = sizes
    cards = range(sum(sizes))
    deals: list[Deal] = []
    for alice in combinations(cards, n_alice):
        rest = [card for card in cards if card not in alice]
        for bob in combinations(rest, n_bob):
            carol = tuple(card for card in rest if card not in bob)
            deals.append((alice, bob, carol))
    return deals


def initial_model(deal: Iterable[Iterable[int] | str] = CLASSIC_DEAL) -> KripkeModel:
    """The model of every deal with the hand sizes of ``deal``, pointed at ``deal``; each
    player's partition groups the deals that give them the same hand.

    >>> model = initial_model(["01", "2", "3"])
    >>> model.n_worlds, model.knowledge["carol"].n_blocks
    (12, 4)
    """
    actual = _check_deal(deal)
    sizes = tuple(len(hand) for hand in actual)
    n_cards = sum(sizes)
    deals = all_deals(sizes)  # type: ignore[arg-type]
    owner = np.array([[player for player, hand in enumerate(d) for _ in hand] for d in deals])
    cards_in_order = np.array([[card for hand in d for card in hand] for d in deals])
    holder = np.empty((len(deals), n_cards), dtype=np.int64)
    np.put_along_axis(holder, cards_in_order, owner, axis=1)
    valuation = np.concatenate([holder == player for player in range(3)], axis=1)
    atoms = tuple(has(player, card).key for player in PLAYERS for card in range(n_cards))
    index = {d: i for i, d in enumerate(deals)}
    knowledge = {}
    for player, name in enumerate(PLAYERS):
        _, labels = np.unique(valuation[:, player * n_cards:(player + 1) * n_cards], axis=0,
                              return_inverse=True)
        knowledge[name] = Partition(labels.reshape(-1))
    return KripkeModel(
        agents=PLAYERS,
        world_names=tuple(deal_name(d) for d in deals),
        atoms=atoms,
        valuation=valuation,
        knowledge=knowledge,
        designated=(index[actual],),
    )


def alice_announces(hands: Iterable[Iterable[int] | str]) -> Formula:
    """Alice announces that her hand is one of ``hands``: ``K_alice (hand1 | hand2 | ...)``.

    >>> str(alice_announces(["01", "23"]))
    'K_alice (has(alice, 0) & has(alice, 1) | has(alice, 2) & has(alice, 3))'
    """
    announced = [holds_hand(ALICE, hand) for hand in hands]
    if not announced:
        raise ModelError("russian cards: Alice must announce at least one hand")
    return Knows(ALICE, _disjunction(announced))


def bob_announces_carol_card(card: int) -> Formula:
    """Bob announces which card Carol holds: ``K_bob has(carol,card)``."""
    return Knows(BOB, has(CAROL, card))


def bob_knows_alice_hand(n_cards: int) -> Formula:
    """Bob knows Alice's hand: he knows whether she holds each card."""
    return _conjunction([KnowsWhether(BOB, has(ALICE, card)) for card in range(n_cards)])


def alice_knows_bob_hand(n_cards: int) -> Formula:
    """Alice knows Bob's hand: she knows whether he holds each card."""
    return _conjunction([KnowsWhether(ALICE, has(BOB, card)) for card in range(n_cards)])


def carol_ignorant(n_cards: int) -> Formula:
    """Carol knows of no card that Alice holds it, nor of any that Bob does:
    ``!K_carol has(alice,k) & !K_carol has(bob,k)`` for every card k."""
    return _conjunction([Not(Knows(CAROL, has(player, card)))
                         for card in range(n_cards) for player in (ALICE, BOB)])


def safety(n_cards: int) -> Formula:
    """What a safe announcement must leave: ``C_{alice,bob,carol} (bob knows Alice's hand &
    Carol is ignorant)``."""
    return CommonKnowledge(PLAYERS, And((bob_knows_alice_hand(n_cards), carol_ignorant(n_cards))))


def _sizes(model: KripkeModel) -> tuple[int, int, int]:
    actual = model.designated[0]
    counts = model.valuation[actual].reshape(3, -1).sum(axis=1)
    return int(counts[0]), int(counts[1]), int(counts[2])


def is_safe(hands: Iterable[Iterable[int] | str],
            model: KripkeModel | KnowledgeStructure | None = None) -> bool:
    """Whether Alice's announcement of ``hands`` is true at the model's deal (default: the
    classic one) and leaves :func:`safety` true there; ``model`` may be a Kripke model or a
    knowledge structure (:func:`knowledge_structure`).

    >>> is_safe(CLASSIC_ANNOUNCEMENT), is_safe(["012", "345", "346", "356", "456"])
    (True, False)
    """
    base = initial_model() if model is None else model
    if isinstance(base, KripkeModel):
        update, n_cards = announce, sum(_sizes(base))
    else:
        from del_core.symbolic.transformers import announce as update

        n_cards = len(base.vocabulary) // 3
    try:
        after = update(base, alice_announces(hands))
    except UpdateError:
        return False
    return after.check(safety(n_cards))


def knowledge_structure(deal: Iterable[Iterable[int] | str] = CLASSIC_DEAL
                        ) -> KnowledgeStructure:
    """Every deal with the hand sizes of ``deal`` as a knowledge structure: the atoms
    ``has(player,card)``, a law saying each card has exactly one holder and each player a hand
    of their size, each player observing their own atoms; the actual state is ``deal``.

    >>> knowledge_structure(["01", "2", "3"]).n_worlds
    12
    """
    from del_core.symbolic.structures import KnowledgeStructure

    actual = _check_deal(deal)
    sizes = tuple(len(hand) for hand in actual)
    n_cards = sum(sizes)
    cards = range(n_cards)
    one_holder = [
        _disjunction([has(player, card) for player in PLAYERS]) for card in cards
    ] + [Not(And((has(first, card), has(second, card))))
         for card in cards for first, second in combinations(PLAYERS, 2)]
    hand_sizes = [
        _disjunction([_conjunction([has(player, card) if card in hand else Not(has(player, card))
                                    for card in cards])
                      for hand in combinations(cards, size)])
        for player, size in zip(PLAYERS, sizes, strict=True)
    ]
    atoms = [has(player, card).key for player in PLAYERS for card in cards]
    observables = {player: [has(player, card).key for card in cards] for player in PLAYERS}
    true = [has(player, card).key for player, hand in zip(PLAYERS, actual, strict=True)
            for card in hand]
    return KnowledgeStructure(atoms, And((*one_holder, *hand_sizes)), observables, actual=true)

def _compatible(first: Hand, second: Hand, limit: int) -> bool:
    return len(set(first) & set(second)) < limit


def candidate_announcements(
    sizes: Iterable[int] = (5, 6, 7), model: KripkeModel | None = None
) -> Iterator[tuple[Hand, ...]]:
    """The announcements of ``sizes`` hands that contain Alice's actual hand and could be safe,
    Alice's hand first and the others in increasing order.

    When Alice holds no more cards than Bob (and Carol holds some), every announced hand is
    reachable from the actual deal (Alice holds her hand; Carol may hold any of her own number
    of the cards outside it, and they miss some hand h': Carol cannot tell that deal from one
    where Alice holds h'). Two announced hands sharing ``a - c`` or more cards (a, c: Alice's
    and Carol's hand sizes) leave a Bob hand disjoint from both, where Bob cannot tell them
    apart, so the announcement is not safe. Only announcements whose hands pairwise share
    fewer cards are listed then; otherwise every announcement is.

    >>> sum(1 for _ in candidate_announcements())
    192
    """
    base = initial_model() if model is None else model
    n_alice, n_bob, n_carol = _sizes(base)
    n_cards = n_alice + n_bob + n_carol
    actual = tuple(int(c) for c in np.flatnonzero(base.valuation[base.designated[0], :n_cards]))
    others = [hand for hand in combinations(range(n_cards), n_alice) if hand != actual]
    prune = n_alice <= n_bob and n_carol >= 1
    limit = n_alice - n_carol

    def extend(chosen: tuple[Hand, ...], pool: list[Hand], missing: int
               ) -> Iterator[tuple[Hand, ...]]:
        if missing == 0:
            yield chosen
            return
        for position, hand in enumerate(pool):
            rest = [h for h in pool[position + 1:] if not prune or _compatible(hand, h, limit)]
            yield from extend((*chosen, hand), rest, missing - 1)

    start = [h for h in others if not prune or _compatible(actual, h, limit)]
    for size in sizes:
        if size < 1:
            raise ModelError(f"russian cards: an announcement holds at least one hand, "
                             f"not {size}")
        yield from extend((actual,), start, size - 1)


def safe_announcements(
    sizes: Iterable[int] = (5, 6, 7), model: KripkeModel | None = None
) -> list[tuple[Hand, ...]]:
    """Every safe announcement among :func:`candidate_announcements`, each checked with the
    model checker (:func:`is_safe`): 102 for the classic deal and five to seven hands.

    >>> len(safe_announcements(sizes=(5,)))
    60
    """
    base = initial_model() if model is None else model
    return [hands for hands in candidate_announcements(sizes, base) if is_safe(hands, base)]
