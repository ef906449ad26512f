"""Drinking logicians: three logicians walk into a bar; the bartender asks "Does everyone want
beer?". The first says "I don't know", the second "I don't know", the third "Yes".

Each logician knows only whether they themselves want beer. The first wants one, or she would
have answered "No"; but she cannot speak for the others. Her "I don't know" tells everyone that
she wants beer; so does the second's. The third, who wants beer too, now knows the answer.

The model (interpreted systems, built with ``from_observations``): worlds are the 2^n wishes,
named ``w`` + one bit per logician (``w110``: l1 and l2 want beer), agents ``l1`` .. ``ln``,
atoms ``beer1`` .. ``beern``; logician i observes ``beer{i}`` only. The question is
:func:`everyone_wants_beer` (``beer1 & ... & beern``); each answer is announced publicly:
"Yes" is ``K_li φ``, "No" ``K_li !φ`` and "I don't know" ``!Kw_li φ`` (:func:`answer_formula`).

>>> [str(a) for a in answers(3)]
["l1: I don't know", "l2: I don't know", 'l3: Yes']
>>> [str(a) for a in answers(3, thirsty=[1, 3])]
["l1: I don't know", 'l2: No', 'l3: No']

As a knowledge structure (:func:`knowledge_structure`, the symbolic backend), the same answers
come for any number of logicians:

>>> said = answers(60, symbolic=True)
>>> [a.text for a in said].count(DONT_KNOW), said[-1].text
(59, 'Yes')
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.models.builders import from_observations
from del_core.models.kripke import KripkeModel
from del_core.semantics.update import announce
from del_core.syntax.formula import And, Atom, Formula, Knows, KnowsWhether, Not

if TYPE_CHECKING:
    from del_core.symbolic.structures import KnowledgeStructure

__all__ = [
    "YES",
    "NO",
    "DONT_KNOW",
    "logician",
    "wants_beer",
    "thirsty_set",
    "initial_model",
    "everyone_wants_beer",
    "answer_formula",
    "Answer",
    "answers",
    "knowledge_structure",
]

YES = "Yes"
"""The answer of a logician who knows that everyone wants beer."""
NO = "No"
"""The answer of a logician who knows that not everyone does."""
DONT_KNOW = "I don't know"
"""The answer of a logician who knows neither."""


def logician(index: int) -> str:
    """The agent name of logician ``index`` (counted from 1): ``l1``, ``l2``, ..."""
    return f"l{index}"


def wants_beer(index: int) -> Atom:
    """The atom ``beer{index}``: logician ``index`` wants beer."""
    return Atom(f"beer{index}")


def _check_size(n: int) -> None:
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ModelError(f"drinking logicians: the number of logicians must be a positive "
                         f"integer, got {n!r}")


def thirsty_set(thirsty: Iterable[int] | str | None, n: int) -> frozenset[int]:
    """The logicians who want beer (counted from 1), from their numbers or a bit string
    (``"101"``: l1 and l3); ``None`` means all of them.

    >>> sorted(thirsty_set("101", 3)), sorted(thirsty_set(None, 2))
    ([1, 3], [1, 2])
    """
    _check_size(n)
    if thirsty is None:
        return frozenset(range(1, n + 1))
    if isinstance(thirsty, str):
        if len(thirsty) != n or set(thirsty) - {"0", "1"}:
            raise ModelError(f"drinking logicians: {thirsty!r} is not a string of {n} bits")
        return frozenset(i + 1 for i, bit in enumerate(thirsty) if bit == "1")
    chosen = frozenset(thirsty)
    outside = sorted(i for i in chosen if not (isinstance(i, int) and 1 <= i <= n))
    if outside:
        raise ModelError(f"drinking logicians: no logician {outside[0]!r} among l1..l{n}")
    return chosen


def initial_model(n: int = 3, thirsty: Iterable[int] | str | None = None) -> KripkeModel:
    """The 2^n possible wishes, logician i seeing only ``beer{i}``, pointed at the world where
    exactly ``thirsty`` want beer (default: everyone).

    >>> model = initial_model(2, thirsty=[2])
    >>> model.world_names, model.world_names[model.designated[0]]
    (('w00', 'w01', 'w10', 'w11'), 'w01')
    """
    chosen = thirsty_set(thirsty, n)
    atoms = [wants_beer(i).name for i in range(1, n + 1)]
    sees = {logician(i): [wants_beer(i).name] for i in range(1, n + 1)}
    return from_observations(sees, atoms, actual={wants_beer(i).name for i in chosen})


def everyone_wants_beer(n: int) -> Formula:
    """The bartender's question: ``beer1 & ... & beern``.

    >>> str(everyone_wants_beer(3))
    'beer1 & beer2 & beer3'
    """
    _check_size(n)
    atoms = [wants_beer(i) for i in range(1, n + 1)]
    return atoms[0] if n == 1 else And(tuple(atoms))


def answer_formula(index: int, text: str, n: int) -> Formula:
    """What logician ``index`` saying ``text`` (``YES``, ``NO`` or ``DONT_KNOW``) announces.

    >>> str(answer_formula(1, DONT_KNOW, 2))
    '!Kw_l1 (beer1 & beer2)'
    """
    question = everyone_wants_beer(n)
    agent = logician(index)
    if text == YES:
        return Knows(agent, question)
    if text == NO:
        return Knows(agent, Not(question))
    if text == DONT_KNOW:
        return Not(KnowsWhether(agent, question))
    raise ModelError(f"drinking logicians: {text!r} is not an answer ({YES!r}, {NO!r}, "
                     f"{DONT_KNOW!r})")


@dataclass(frozen=True)
class Answer:
    """One logician's truthful answer and the model after it was heard by all."""

    index: int
    text: str
    model: KripkeModel | KnowledgeStructure

    @property
    def speaker(self) -> str:
        """The agent who answers."""
        return logician(self.index)

    def __str__(self) -> str:
        return f"{self.speaker}: {self.text}"


def knowledge_structure(n: int = 3, thirsty: Iterable[int] | str | None = None
                        ) -> KnowledgeStructure:
    """The wishes as a knowledge structure: vocabulary ``beer1`` .. ``beern``, law ``true``,
    logician i observing ``beer{i}``, the actual state where exactly ``thirsty`` want beer.

    >>> knowledge_structure(2, thirsty=[2]).check("K_l2 beer2 & !Kw_l1 beer2")
    True
    """
    from del_core.symbolic.structures import KnowledgeStructure

    chosen = thirsty_set(thirsty, n)
    atoms = [wants_beer(i).name for i in range(1, n + 1)]
    sees = {logician(i): [wants_beer(i).name] for i in range(1, n + 1)}
    return KnowledgeStructure(atoms, "true", sees, actual=[wants_beer(i).name for i in chosen])


def answers(n: int = 3, thirsty: Iterable[int] | str | None = None, *,
            symbolic: bool = False) -> list[Answer]:
    """Each logician in turn answers the question truthfully ("Yes" if she knows everyone
    wants beer, "No" if she knows not, "I don't know" otherwise); every answer is announced.
    With ``symbolic`` the model is a knowledge structure (:func:`knowledge_structure`).

    >>> [str(a) for a in answers(2, thirsty="01")]
    ['l1: No', 'l2: No']
    """
    if symbolic:
        from del_core.symbolic.transformers import announce as announce_symbolically

        return _answers(n, knowledge_structure(n, thirsty), announce_symbolically)
    return _answers(n, initial_model(n, thirsty), announce)


def _answers(n: int, model: KripkeModel | KnowledgeStructure, announce_to_all: object
             ) -> list[Answer]:
    said: list[Answer] = []
    for index in range(1, n + 1):
        text = next(option for option in (YES, NO, DONT_KNOW)
                    if model.check(answer_formula(index, option, n)))
        model = announce_to_all(model, answer_formula(index, text, n))  # type: ignore[operator]
        said.append(Answer(index, text, model))
    return said
