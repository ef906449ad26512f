"""Dining cryptographers: n cryptographers at a round table learn whether one of them or the
NSA paid for dinner, without learning which of them.

Each pair of neighbours shares a coin that only the two of them see; each cryptographer
announces the exclusive or of the two coins they see and of whether they paid. The parity of
all announcements says whether a cryptographer paid (odd) or the NSA (even), and a payer stays
anonymous to the others.

The model (SMCDEL's encoding): atoms ``nsa`` (the NSA paid), ``paid1`` .. ``paidn`` and
``coin1`` .. ``coinn`` (coin i lies between cryptographer i and i + 1, coin n between n and 1);
agents ``d1`` .. ``dn``; the law says exactly one of ``nsa``, ``paid1`` .. ``paidn`` holds;
cryptographer i observes ``paid{i}`` and the coins ``coin{i-1}`` and ``coin{i}``.
:func:`knowledge_structure` builds it symbolically for any n, :func:`initial_model` explicitly
for small n (2^n (n + 1) worlds).

>>> structure = knowledge_structure(3, payer=2)
>>> after = announce_all(structure)
>>> after.check(anonymity(3)), after.check(everyone_knows_whether_a_cryptographer_paid(3))
(True, True)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.models.builders import from_observations
from del_core.models.kripke import KripkeModel
from del_core.syntax.formula import (
    And,
    Atom,
    CommonKnowledge,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Or,
)

if TYPE_CHECKING:
    from del_core.symbolic.structures import KnowledgeStructure

__all__ = [
    "NSA",
    "cryptographer",
    "paid",
    "coin",
    "exactly_one_payer",
    "announcement",
    "announcements",
    "anonymity",
    "everyone_knows_whether_a_cryptographer_paid",
    "knowledge_structure",
    "initial_model",
    "announce_all",
]

NSA = Atom("nsa")
"""The NSA paid."""


def _check(n: int, payer: int | None) -> None:
    if not isinstance(n, int) or isinstance(n, bool) or n < 3:
        raise ModelError(f"dining cryptographers: need at least 3 cryptographers, got {n!r}")
    if payer is not None and not (isinstance(payer, int) and 1 <= payer <= n):
        raise ModelError(f"dining cryptographers: payer {payer!r} is not one of 1..{n} "
                         "(None: the NSA paid)")


def cryptographer(index: int) -> str:
    """The agent name of cryptographer ``index`` (from 1): ``d1``, ``d2``, ..."""
    return f"d{index}"


def paid(index: int) -> Atom:
    """``paid{index}``: cryptographer ``index`` paid."""
    return Atom(f"paid{index}")


def coin(index: int) -> Atom:
    """``coin{index}``: the coin between cryptographer ``index`` and the next one shows heads."""
    return Atom(f"coin{index}")


def _seen_coins(index: int, n: int) -> tuple[Atom, Atom]:
    return coin(n if index == 1 else index - 1), coin(index)


def exactly_one_payer(n: int) -> Formula:
    """The law: exactly one of ``nsa``, ``paid1`` .. ``paidn``.

    >>> str(exactly_one_payer(3)).count("&") > 0
    True
    """
    payers = [NSA, *(paid(i) for i in range(1, n + 1))]
    return Or(tuple(And((payer, *(Not(other) for other in payers if other is not payer)))
                    for payer in payers))


def announcement(index: int, n: int) -> Formula:
    """The parity cryptographer ``index`` announces: of its coins and of whether it paid,
    ``paid{i} <-> coin{i-1} <-> coin{i}`` (true when an odd number of them hold); it says
    whether this holds.

    >>> str(announcement(1, 3))
    'paid1 <-> coin3 <-> coin1'
    """
    left, right = _seen_coins(index, n)
    return Iff(paid(index), Iff(left, right))


def announcements(model: KripkeModel | KnowledgeStructure) -> Formula:
    """What the cryptographers say at the model's actual state, as one public announcement:
    each parity, or its negation where it is false."""
    n = len(model.agents)
    said = [announcement(i, n) for i in range(1, n + 1)]
    return And(tuple(f if model.check(f) else Not(f) for f in said))


def anonymity(n: int) -> Formula:
    """If the NSA paid, that is common knowledge; if cryptographer i paid, no other knows it.

    >>> str(anonymity(3)).startswith("(nsa -> C_{d1,d2,d3} nsa) & (paid1 -> !K_d2 paid1")
    True
    """
    agents = tuple(cryptographer(i) for i in range(1, n + 1))
    parts: list[Formula] = [Implies(NSA, CommonKnowledge(agents, NSA))]
    for i in range(1, n + 1):
        others = [Not(Knows(cryptographer(j), paid(i))) for j in range(1, n + 1) if j != i]
        parts.append(Implies(paid(i), And(tuple(others))))
    return And(tuple(parts))


def everyone_knows_whether_a_cryptographer_paid(n: int) -> Formula:
    """Each cryptographer knows whether the NSA paid: ``Kw_d1 nsa & ... & Kw_dn nsa``."""
    return And(tuple(KnowsWhether(cryptographer(i), NSA) for i in range(1, n + 1)))


def _observables(n: int) -> dict[str, list[str]]:
    return {cryptographer(i): [paid(i).name, *(c.name for c in _seen_coins(i, n))]
            for i in range(1, n + 1)}


def _atoms(n: int) -> list[str]:
    """``nsa``, then each cryptographer's ``paid`` atom beside its coin: the order of the
    structure's variables, which keeps each announcement's atoms together in the BDDs."""
    return [NSA.name, *(name for i in range(1, n + 1) for name in (paid(i).name, coin(i).name))]


def _actual(payer: int | None, heads: set[int]) -> list[str]:
    return [NSA.name if payer is None else paid(payer).name,
            *(coin(i).name for i in sorted(heads))]


def knowledge_structure(n: int, payer: int | None = None, heads: set[int] | None = None
                        ) -> KnowledgeStructure:
    """The table as a knowledge structure, pointed at the state where ``payer`` paid (None:
    the NSA) and the coins ``heads`` show heads (default: none)."""
    from del_core.symbolic.structures import KnowledgeStructure

    _check(n, payer)
    return KnowledgeStructure(_atoms(n), exactly_one_payer(n), _observables(n),
                              actual=_actual(payer, heads or set()))


def initial_model(n: int, payer: int | None = None, heads: set[int] | None = None
                  ) -> KripkeModel:
    """The same table as an explicit model (2^n (n + 1) worlds, for small n).

    >>> initial_model(3).n_worlds
    32
    """
    _check(n, payer)
    payers = [NSA.name, *(paid(i).name for i in range(1, n + 1))]
    worlds = [[who, *(coin(i + 1).name for i in range(n) if bits >> (n - 1 - i) & 1)]
              for who in payers for bits in range(2 ** n)]
    return from_observations(_observables(n), _atoms(n), worlds=worlds,
                             actual=set(_actual(payer, heads or set())))


def announce_all(model: KripkeModel | KnowledgeStructure) -> KripkeModel | KnowledgeStructure:
    """The model after every cryptographer has made their announcement."""
    if isinstance(model, KripkeModel):
        from del_core.semantics.update import announce

        return announce(model, announcements(model))
    from del_core.symbolic.transformers import announce as announce_symbolically

    return announce_symbolically(model, announcements(model))
