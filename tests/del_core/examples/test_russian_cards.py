"""Russian cards: the deal model, the classic announcements and the 102 safe announcements."""

from __future__ import annotations

import random
from itertools import combinations

import numpy as np
import pytest

from del_core.errors import ModelError
from del_core.examples import russian_cards as rc
from del_core.semantics.update import announce
from del_core.syntax.formula import And, CommonKnowledge

HANDS = list(combinations(range(7), 3))


def carol_ignorance_holds(members: np.ndarray) -> np.ndarray:
    """For announcements given as boolean rows over HANDS (each containing 012): whether Carol
    is ignorant at every deal they leave, straight from the definition: for each card c she may
    hold, among the announced hands without c, every other card is in some and missing from
    some."""
    contains = np.array([[card in hand for card in range(7)] for hand in HANDS])
    ignorant = np.ones(len(members), dtype=bool)
    for carol in range(7):
        possible = members & ~contains[:, carol]
        count = possible.sum(axis=1)
        holding = possible.astype(np.int32) @ contains.astype(np.int32)
        for card in set(range(7)) - {carol}:
            mixed = (holding[:, card] > 0) & (holding[:, card] < count)
            ignorant &= (count == 0) | mixed
    return ignorant


def bob_always_knows(members: np.ndarray) -> np.ndarray:
    """No two announced hands share two cards (else some Bob hand misses both)."""
    shares_two = np.array([[len(set(a) & set(b)) == 2 for b in HANDS] for a in HANDS])
    overlap = members.astype(np.int32) @ shares_two.astype(np.int32)
    return (overlap * members).sum(axis=1) == 0


def rows(announcements: list[tuple[tuple[int, ...], ...]]) -> np.ndarray:
    members = np.zeros((len(announcements), len(HANDS)), dtype=bool)
    for row, hands in enumerate(announcements):
        members[row, [HANDS.index(hand) for hand in hands]] = True
    return members


def test_deal_model() -> None:
    model = rc.initial_model()
    assert model.n_worlds == 140
    assert len(set(model.world_names)) == 140
    assert model.world_names[model.designated[0]] == "012|345|6"
    assert [model.knowledge[p].n_blocks for p in rc.PLAYERS] == [35, 35, 7]
    owners = model.valuation.reshape(140, 3, 7)
    assert (owners.sum(axis=1) == 1).all()
    assert owners.sum(axis=2).tolist() == [[3, 3, 1]] * 140
    assert model.check("K_alice has(alice,0) & !K_alice has(bob,3) & K_carol has(carol,6)")


def test_the_classic_announcement_and_bobs_answer() -> None:
    model = rc.initial_model()
    after_alice = announce(model, rc.alice_announces(rc.CLASSIC_ANNOUNCEMENT))
    assert after_alice.n_worlds == 20
    assert after_alice.check(rc.bob_knows_alice_hand(7))
    assert after_alice.check(CommonKnowledge((rc.ALICE, rc.BOB), rc.bob_knows_alice_hand(7)))
    assert after_alice.check(CommonKnowledge(rc.PLAYERS, rc.carol_ignorant(7)))
    assert not after_alice.check(rc.alice_knows_bob_hand(7))
    after_bob = announce(after_alice, rc.bob_announces_carol_card(6))
    both_know = And((rc.alice_knows_bob_hand(7), rc.bob_knows_alice_hand(7)))
    assert after_bob.check(CommonKnowledge(rc.PLAYERS, both_know))
    assert after_bob.check(CommonKnowledge(rc.PLAYERS, rc.carol_ignorant(7)))


@pytest.mark.parametrize(
    ("hands", "safe"),
    [
        (rc.CLASSIC_ANNOUNCEMENT, True),
        (["012", "034", "056", "135", "146", "236", "245"], True),
        (["012", "034", "056", "135", "245"], False),  # Carol learns a card at some deal
        (["012", "034", "056", "135", "136"], False),  # 135 and 136 share two cards
        (["012", "345", "346", "356", "456"], False),  # Bob knows here, not at every deal
        (["034", "056", "135", "146", "236"], False),  # false: Alice holds 012
        (["012", "034", "056"], False),
    ],
)
def test_specific_announcements(hands, safe: bool) -> None:
    assert rc.is_safe(hands) is safe


def test_specific_announcements_agree_with_the_definition() -> None:
    chosen = [((0, 1, 2), *hands) for hands in
              [((0, 3, 4), (0, 5, 6), (1, 3, 5), (2, 4, 6)),
               ((0, 3, 4), (0, 5, 6), (1, 3, 5), (2, 4, 5)),
               ((0, 3, 5), (0, 4, 6), (1, 3, 4), (2, 5, 6), (1, 5, 6))]]
    expected = carol_ignorance_holds(rows(chosen)) & bob_always_knows(rows(chosen))
    assert [rc.is_safe(hands) for hands in chosen] == expected.tolist()


def test_102_of_the_five_to_seven_hand_announcements_are_safe() -> None:
    safe = rc.safe_announcements()
    assert len(safe) == 102
    assert [sum(1 for hands in safe if len(hands) == size) for size in (5, 6, 7)] == [60, 36, 6]
    assert all(hands[0] == (0, 1, 2) for hands in safe)
    assert tuple(sorted(rc.CLASSIC_ANNOUNCEMENT)) in {tuple(sorted(h)) for h in safe}
    members = rows(safe)
    assert (carol_ignorance_holds(members) & bob_always_knows(members)).all()


def test_announcements_with_hands_sharing_two_cards_are_never_safe() -> None:
    generator = random.Random(4)
    others = [hand for hand in HANDS if hand != (0, 1, 2)]
    tested = 0
    while tested < 40:
        hands = ((0, 1, 2), *generator.sample(others, generator.choice([4, 5, 6])))
        if bob_always_knows(rows([hands]))[0]:
            continue
        assert not rc.is_safe(hands), hands
        tested += 1


def test_a_permuted_deal_has_the_permuted_safe_announcement() -> None:
    permutation = [3, 4, 5, 0, 1, 2, 6]
    deal = [[permutation[c] for c in hand] for hand in rc.CLASSIC_DEAL]
    model = rc.initial_model(deal)
    assert model.world_names[model.designated[0]] == "345|012|6"
    moved = [[permutation[c] for c in hand] for hand in rc.CLASSIC_ANNOUNCEMENT]
    assert rc.is_safe(moved, model)
    assert not rc.is_safe(rc.CLASSIC_ANNOUNCEMENT, model)


def test_other_card_counts() -> None:
    model = rc.initial_model(["0", "1", "2"])
    assert model.n_worlds == 6
    assert rc.safe_announcements(sizes=(1, 2, 3), model=model) == []
    bigger = rc.initial_model(["012", "3456", "7"])
    assert bigger.n_worlds == 8 * 35
    assert bigger.world_names[bigger.designated[0]] == "012|3456|7"


@pytest.mark.parametrize(
    ("deal", "message"),
    [
        (["012", "345"], "three hands"),
        (["012", "345", "5"], "each exactly once"),
        (["012", "34x", "6"], "not a hand"),
        (["0012", "345", "6"], "distinct cards"),
    ],
)
def test_bad_deals(deal, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        rc.initial_model(deal)


@pytest.mark.slow
def test_every_announcement_of_five_to_seven_hands_by_the_definition() -> None:
    """All 1,669,536 announcements containing 012, none pruned: 102 are safe, the same 102."""
    others = [index for index, hand in enumerate(HANDS) if hand != (0, 1, 2)]
    found = set()
    for extra in (4, 5, 6):
        chosen = np.array(list(combinations(others, extra)), dtype=np.int64)
        members = np.zeros((len(chosen), len(HANDS)), dtype=bool)
        members[np.arange(len(chosen))[:, None], chosen] = True
        members[:, HANDS.index((0, 1, 2))] = True
        safe = bob_always_knows(members) & carol_ignorance_holds(members)
        found |= {frozenset(np.flatnonzero(row).tolist()) for row in members[safe]}
    expected = {frozenset(HANDS.index(hand) for hand in hands)
                for hands in rc.safe_announcements()}
    assert found == expected
    assert len(found) == 102


