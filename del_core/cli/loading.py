"""What ``del-check`` reads: the model file in the form the backend wants, the event models,
the steps and the formulas, all loaded and parsed into one :class:`Plan` before anything runs.

``--backend auto`` (the default) keeps each file's form: a knowledge- or belief-structure file
or SMCDEL input is checked symbolically, a file that lists worlds explicitly; ``symbolic``
translates a Kripke model to a structure, ``explicit`` lists a structure's worlds (within the
world budget).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from del_core.budget import Budget
from del_core.cli.arguments import StepKind
from del_core.cli.errors import UsageError
from del_core.errors import DelError, FormulaSyntaxError
from del_core.messages import quoted, shortened
from del_core.syntax.formula import Formula, is_name

if TYPE_CHECKING:  # the models (and numpy with them) load when a model file is read
    from del_core.io.smcdel import Query
    from del_core.models.events import EventModel
    from del_core.models.kripke import KripkeModel
    from del_core.symbolic.structures import Structure

__all__ = ["LoadedInput", "Plan", "is_structure", "load_input", "load_plan", "parse_formula",
           "shown_path"]

#: How many characters of a file name messages show (a longer text is no file name anyway).
_PATH_WIDTH = 240


def shown_path(path: str) -> str:
    """A file name as messages show it: whole, unless it is longer than any file name."""
    return shortened(path, width=_PATH_WIDTH)


def is_structure(model: object) -> bool:
    """Whether the model is a knowledge or belief structure, told without importing either
    backend (the Kripke models load numpy): a structure exists only once its module is."""
    module = sys.modules.get("del_core.symbolic.structure_base")
    return module is not None and isinstance(model, module.Structure)


def parse_formula(text: str, label: str, parsed: dict[str, Formula] | None = None) -> Formula:
    """The formula; a syntax error names it by ``label``, whose ``{}`` stands for the text,
    quoted shortened around the error, so the message says which argument is wrong. With
    ``parsed`` (the command line's formulas by text), a text given again (the muddy children's
    "nobody knows", once per round) is parsed once and is the same object, which the
    diagnostics then read once."""
    from del_core.syntax.parser import parse

    if parsed is not None and text in parsed:
        return parsed[text]
    try:
        formula = parse(text)
        if parsed is not None:
            parsed[text] = formula
    except FormulaSyntaxError as error:
        raise UsageError(f"{label.format(quoted(text, at=error.offset))}: {error}") from None
    return formula


def _split_update(text: str, label: str) -> tuple[str, str | None]:
    """FILE or FILE:EVENT; split at the last ':' only when the whole text is not a file."""
    if os.path.exists(text) or ":" not in text:
        return text, None
    path, _, event = text.rpartition(":")
    if not event:
        raise UsageError(f"{label}: event name missing after ':' (write FILE or FILE:EVENT)")
    return path, event


def _load_event_file(path: str, max_input_size: int) -> EventModel:
    """An event-model file (a symbolic one is for ``--update`` only: formulas name events)."""
    from del_core.models.events import EventModel

    event_model = _load_update_file(path, max_input_size)
    if not isinstance(event_model, EventModel):
        raise UsageError(f"{shown_path(path)}: a symbolic event model's events have no names "
                         "for [E:e] to use (apply it with --update FILE)")
    return event_model


def _load_update_file(path: str, max_input_size: int) -> object:
    """An event-model file or a symbolic event-model file, for ``--update``."""
    from del_core.io.any_model import load_any_event_model

    return load_any_event_model(path, name=shown_path(path), max_input_size=max_input_size)


@dataclass(frozen=True)
class LoadedInput:
    """A model file read for a backend: a Kripke model or a structure, its event models and
    the queries of SMCDEL input (none for other files)."""

    model: KripkeModel | Structure
    event_models: Mapping[str, EventModel]
    queries: tuple[Query, ...] = ()


def load_input(source: str, backend: str, *, name: str | None = None,
               max_input_size: int | None = None, budget: Budget | None = None,
               max_vocabulary: int | None = None) -> LoadedInput:
    """Read MODEL in whichever form it has (within the input limit and the size budget) and
    translate it for the chosen backend."""
    from del_core.io.any_model import load_any_model_file
    from del_core.io.sources import MAX_INPUT_SIZE

    loaded = load_any_model_file(source, name=name, budget=budget, max_input_size=(
        MAX_INPUT_SIZE if max_input_size is None else max_input_size),
        max_vocabulary=max_vocabulary)
    # told apart by what they hold, so that each kind imports only its own modules (an
    # explicit model nothing symbolic, a structure no numpy)
    explicit = hasattr(loaded, "model")
    if explicit:  # a Kripke-model file
        result = LoadedInput(loaded.model, loaded.event_models)  # type: ignore[attr-defined]
    elif hasattr(loaded, "queries"):  # SMCDEL input
        result = LoadedInput(loaded.structure, {}, loaded.queries)  # type: ignore[attr-defined]
    else:  # a structure file
        result = LoadedInput(loaded.structure, loaded.event_models)  # type: ignore[attr-defined]
    if backend == "symbolic" and explicit:
        from del_core.extras import require

        require("dd.cudd", "symbolic", "--backend symbolic")
        from del_core.symbolic.translation import to_symbolic

        return replace(result, model=to_symbolic(result.model))  # type: ignore[arg-type]
    if backend == "explicit" and not explicit:
        from del_core.symbolic.translation import to_explicit

        return replace(result, model=to_explicit(result.model))  # type: ignore[arg-type]
    return result


@dataclass(frozen=True)
class Plan:
    """Everything the command line asks for, loaded and parsed."""

    model: KripkeModel | Structure
    event_models: Mapping[str, EventModel]
    steps: tuple[tuple[str, StepKind, object], ...]  # (label, kind, payload)
    formulas: tuple[Formula, ...]
    texts: tuple[str, ...]
    budget: Budget
    queries: tuple[Query, ...] = ()  # of SMCDEL input

    def formula_label(self, index: int) -> str:
        """How error messages name formula ``index`` (0-based): its number and its text
        (shortened when long)."""
        return f"formula {index + 1} ({quoted(self.texts[index])})"


def _event_models(args: argparse.Namespace, loaded: LoadedInput) -> dict[str, EventModel]:
    """MODEL's event models and those of ``--events``, checked against MODEL's agents."""
    event_models: dict[str, EventModel] = dict(loaded.event_models)
    for entry in args.events:
        name, separator, path = entry.partition("=")
        if not separator or not name or not path:
            raise UsageError(f"--events {quoted(entry)}: expected NAME=FILE")
        if not is_name(name):
            raise UsageError(f"--events {quoted(entry)}: invalid event model name "
                             f"{quoted(name)} (names are [A-Za-z][A-Za-z0-9_]*, not a keyword, "
                             "not beginning with a modal prefix, as in formulas [NAME:e])")
        event_model = _load_event_file(path, args.max_input_size)
        difference = event_model.agents_difference(loaded.model.agents)
        if difference:
            raise UsageError(f"--events {quoted(entry)}: {difference}")
        event_models[name] = event_model
    return event_models


def _steps(args: argparse.Namespace, parsed: dict[str, Formula]
           ) -> tuple[tuple[str, StepKind, object], ...]:
    """Each ``--announce`` and ``--update`` as (label, kind, formula or (event model, event))."""
    steps: list[tuple[str, StepKind, object]] = []
    for index, step in enumerate(args.steps, start=1):
        if step.kind is StepKind.ANNOUNCE:
            label = f"--announce {{}} (step {index})"
            steps.append((label.format(quoted(step.text)), StepKind.ANNOUNCE,
                          parse_formula(step.text, label, parsed)))
        else:
            label = f"--update {shown_path(step.text)} (step {index})"
            path, event = _split_update(step.text, label)
            event_model = _load_update_file(path, args.max_input_size)
            if event is not None:
                if hasattr(event_model, "to_event_model"):
                    raise UsageError(f"{label}: a symbolic event model's events have no names "
                                     f"({quoted(event)}): its designated formula chooses them")
                try:
                    event_model.event(event)
                except DelError as error:
                    raise UsageError(f"{label}: {error}") from None
            steps.append((label, StepKind.UPDATE, (event_model, event)))
    return tuple(steps)


def load_plan(args: argparse.Namespace) -> Plan:
    """Everything the parsed command line names, loaded, validated and parsed, so nothing is
    printed before every input is known to be good."""
    budget = Budget(max_worlds=args.max_worlds)
    loaded = load_input(args.model, args.backend, name=None if args.model == "-" else
                        shown_path(args.model), max_input_size=args.max_input_size,
                        budget=budget, max_vocabulary=args.max_vocabulary)
    event_models = _event_models(args, loaded)
    parsed: dict[str, Formula] = {}
    steps = _steps(args, parsed)
    formulas = tuple(
        parse_formula(text, f"formula {index} ({{}})", parsed)
        for index, text in enumerate(args.formulas, start=1)
    )
    return Plan(loaded.model, event_models, steps, formulas, tuple(args.formulas), budget,
                loaded.queries)
