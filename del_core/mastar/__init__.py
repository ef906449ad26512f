"""Problems in the action language mA*, the input of the planners deep and EFP: the statements
of a file read (:mod:`~del_core.mastar.parser`), its actions and goal gathered
(:mod:`~del_core.mastar.domain`), its initial state built as deep builds it
(:mod:`~del_core.mastar.initial`), all of it at once by :func:`load_problem`."""

from __future__ import annotations

from del_core.mastar.problem import MAProblem, load_problem, problem_from_text

__all__ = ["MAProblem", "load_problem", "problem_from_text"]
