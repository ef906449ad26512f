"""The classic DEL puzzles as parametrised library modules, shared by tests, benchmarks and
docs: muddy children, Sally-Anne, Russian cards, consecutive numbers, drinking logicians, sum
and product, dining cryptographers, and a toy of robots reaching consensus by common knowledge
(the paper's own example is ``epiplan.epistemic.example``)."""

from del_core.examples import (
    consecutive_numbers,
    dining_cryptographers,
    drinking_logicians,
    muddy_children,
    robots,
    russian_cards,
    sally_anne,
    sum_and_product,
)

__all__ = [
    "consecutive_numbers",
    "dining_cryptographers",
    "drinking_logicians",
    "muddy_children",
    "robots",
    "russian_cards",
    "sally_anne",
    "sum_and_product",
]
