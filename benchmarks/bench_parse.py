"""Parse throughput of the formula language: formulas and characters per second.

Generates formulas of about 10, 100, 1,000, 10,000 and 100,000 characters (a fixed seed, every
construct of the language) and times ``parse`` on each, reporting medians over repeats; also
the one-off cost of building the parser, printing (``to_text``) and two deep inputs.

    python benchmarks/bench_parse.py [--repeats N]
"""

from __future__ import annotations

import argparse
import random
import statistics
import time

from del_core.syntax import parser as parser_module
from del_core.syntax.formula import (
    And,
    Announcement,
    Atom,
    Believes,
    CommonKnowledge,
    EventUpdate,
    EverybodyKnows,
    Formula,
    Iff,
    Implies,
    Knows,
    KnowsWhether,
    Not,
    Observes,
    Or,
    Predicate,
    Top,
)
from del_core.syntax.parser import parse
from del_core.syntax.printer import to_text

SIZES = (10, 100, 1_000, 10_000, 100_000)
AGENTS = ("a", "b", "robot_2")


def random_formula(rng: random.Random, depth: int) -> Formula:
    """A random formula at most ``depth`` deep over a few atoms and agents."""
    if depth == 0 or rng.random() < 0.25:
        return rng.choice(
            [Atom("p"), Atom("muddy_a"), Predicate("track", ("A1", "p11_2")),
             Observes("A1", "A2"), Top()]
        )
    below = depth - 1
    choice = rng.randrange(11)
    if choice == 0:
        return Not(random_formula(rng, below))
    if choice in (1, 2):
        return And(tuple(random_formula(rng, below) for _ in range(rng.randint(2, 3))))
    if choice == 3:
        return Or(tuple(random_formula(rng, below) for _ in range(rng.randint(2, 3))))
    if choice == 4:
        return Implies(random_formula(rng, below), random_formula(rng, below))
    if choice == 5:
        return Iff(random_formula(rng, below), random_formula(rng, below))
    if choice == 6:
        kind = rng.choice([Knows, Believes, KnowsWhether])
        return kind(rng.choice(AGENTS), random_formula(rng, below))
    if choice == 7:
        kind = rng.choice([EverybodyKnows, CommonKnowledge])
        return kind(tuple(rng.sample(AGENTS, 2)), random_formula(rng, below))
    if choice == 8:
        return Announcement(random_formula(rng, below), random_formula(rng, below))
    if choice == 9:
        return EventUpdate("E", rng.choice(["e", None]), random_formula(rng, below))
    return Knows(rng.choice(AGENTS), random_formula(rng, below))


def formula_text_of_size(size: int, seed: int = 0) -> str:
    """A formula text of about ``size`` characters: a chain of random clauses, grouped."""
    rng = random.Random(seed)
    depth = 1 if size <= 10 else 3
    clauses: list[str] = []
    length = 0
    while True:
        clause = to_text(random_formula(rng, depth))
        if clauses and length + len(clause) + 3 > size * 1.1:
            break
        clauses.append(f"({clause})" if len(clauses) % 2 else clause)
        length += len(clause) + 3
        if length >= size:
            break
    return " & ".join(clauses)


def median_seconds(action, repeats: int) -> float:
    """The median wall time of ``action()`` over ``repeats`` runs, each run long enough to time."""
    start = time.perf_counter()
    action()
    single = max(time.perf_counter() - start, 1e-7)
    inner = max(1, int(0.05 / single))
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            action()
        samples.append((time.perf_counter() - start) / inner)
    return statistics.median(samples)


def main() -> None:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--repeats", type=int, default=7, help="timed repeats per size")
    repeats = options.parse_args().repeats

    parser_module._parser.cache_clear()
    start = time.perf_counter()
    parse("p")
    print(f"building the parser (first parse): {1000 * (time.perf_counter() - start):.1f} ms")
    print()
    print(f"{'target':>8} {'chars':>8} {'parse ms':>10} {'formulas/s':>11} {'chars/s':>11} "
          f"{'print ms':>9}")
    for size in SIZES:
        text = formula_text_of_size(size)
        formula = parse(text)
        assert parse(to_text(formula)) == formula
        parse_time = median_seconds(lambda text=text: parse(text), repeats)
        print_time = median_seconds(lambda formula=formula: to_text(formula), repeats)
        print(f"{size:>8} {len(text):>8} {1000 * parse_time:>10.3f} {1 / parse_time:>11,.0f} "
              f"{len(text) / parse_time:>11,.0f} {1000 * print_time:>9.3f}")
    print()
    for name, text in (
        ("10,000 nested negations", "!" * 10_000 + "p"),
        ("10,000 nested parentheses", "(" * 10_000 + "p" + ")" * 10_000),
        ("10,000 nested K_a", "K_a " * 10_000 + "p"),
    ):
        seconds = median_seconds(lambda text=text: parse(text), repeats)
        print(f"{name}: {1000 * seconds:.1f} ms ({len(text) / seconds:,.0f} chars/s)")


if __name__ == "__main__":
    main()
