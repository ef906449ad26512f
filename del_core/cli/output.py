"""What ``del-check`` prints and writes: the answers (lines or one JSON array), the saved model
and its picture (all or nothing), and standard output that reports its own failures."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, TextIO

from del_core.cli.errors import UsageError
from del_core.syntax.formula import Formula

if TYPE_CHECKING:
    from del_core.models.events import EventModel
    from del_core.models.kripke import KripkeModel

__all__ = ["Answer", "print_answers", "write_outputs", "write_standard_output"]


@dataclass(frozen=True)
class Answer:
    """The result for one formula."""

    formula: Formula
    holds: bool
    worlds: tuple[str, ...]
    explanation: object | None


def write_outputs(model: KripkeModel | None, event_models: Mapping[str, EventModel],
                  args: argparse.Namespace, *, saved_text: str | None = None) -> None:
    """Write the saved model and the picture together or not at all: both are made in memory
    first, then written through temporary files that replace the targets only once both are
    complete and both targets were checked (regular files or new ones, not the same file
    twice), the first put back if the second still fails (``--save-model -`` writes the model
    to standard output instead).

    The saved file carries the event models formulas could name (MODEL's ``event_models`` and
    ``--events``), so it answers formulas as this command did; ``saved_text``, when given, is
    the file to save instead of the model's (a structure file), and ``model`` is then needed
    only for the picture."""
    files: list[tuple[str, bytes]] = []
    model_text = saved_text
    if args.save_model and model_text is None:
        from del_core.io import dumps_model

        assert model is not None
        model_text = dumps_model(model, event_models=event_models)
    if args.save_model:
        assert model_text is not None
        if args.save_model != "-":
            files.append((args.save_model, model_text.encode("utf-8")))
    if args.render:
        from del_core.render import picture

        assert model is not None
        files.append((args.render, picture(model, args.render)))
    if files:
        from del_core.files import write_files_atomically

        write_files_atomically(files)
    if args.save_model == "-" and model_text is not None:
        write_standard_output(model_text)


def write_standard_output(text: str) -> None:
    """Write ``text`` to standard output and flush it, so that a failure (a full disk, a
    closed pipe) is an error that says "standard output" while the program can still say it."""
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as error:
        if sys.stdout is sys.__stdout__:  # what is still buffered cannot fail again at exit
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            os.close(devnull)
        raise UsageError(f"cannot write to standard output: {error.strerror or error}"
                         ) from None


def print_answers(answers: Sequence[Answer], args: argparse.Namespace, out: TextIO) -> None:
    """Print the answers on ``out``: one line each (true/false, or the worlds with
    ``--worlds``) with any explanation indented below, or one JSON array with ``--json``."""
    if args.json:
        records = []
        for answer in answers:
            record: dict[str, object] = {
                "formula": str(answer.formula),
                "holds": answer.holds,
                "worlds": list(answer.worlds) if answer.worlds is not None else None,
            }
            if args.explain:
                record["explanation"] = (
                    answer.explanation.to_dict() if answer.explanation is not None else None
                )
            records.append(record)
        from del_core.io.writing import json_text

        out.write(json_text(records) + "\n")
        return
    for answer in answers:
        if args.worlds:
            out.write(f"{answer.formula}\t{' '.join(answer.worlds)}\n")
        else:
            out.write("true\n" if answer.holds else "false\n")
        if answer.explanation is not None:
            for line in str(answer.explanation).splitlines():
                out.write(f"  {line}\n")
