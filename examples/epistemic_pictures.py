"""Draw the pictures of docs/epistemic.md: two robots with two behaviours each separate, then
A2 fails to its second particle.

Each picture is one robot's own model (its designated worlds, the ones it cannot rule out, with
a double border), drawn with only that robot's copies of the atoms so the labels stay short.

Run: ``python examples/epistemic_pictures.py [OUTPUT_FOLDER]`` (default ``docs/img``); Graphviz's
``dot`` makes the nicer pictures, matplotlib is the fallback.
"""

from __future__ import annotations

import sys
from pathlib import Path

from del_core import KripkeModel
from del_core.render import render
from epiplan.epistemic import Failure, Separation, Team


def own_copies(model: KripkeModel, robot: int) -> KripkeModel:
    """The model with only robot ``robot``'s copies of the atoms (``track(Aj, p{robot}j_b)``,
    its anchor, its observations) and no atom that is false everywhere."""
    prefix = f"p{robot}"
    keep = [k for k, atom in enumerate(model.atoms)
            if model.valuation[:, k].any() and (
                (atom.startswith("track(") and atom.split(",")[1].startswith(prefix))
                or atom.startswith(f"anchor(A{robot},") or atom.startswith(f"A{robot}@"))]
    return KripkeModel(model.agents, model.world_names, tuple(model.atoms[k] for k in keep),
                       model.valuation[:, keep], model.knowledge, model.designated,
                       model.belief)


def main(folder: str = "docs/img") -> None:
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    team = Team.start(2, (2.0, 1.0)).apply(Separation())
    failed = team.apply(Failure(2, speed_cap=1.0))
    pictures = {
        "epistemic_apart_A1.png": own_copies(team.state(1).model, 1),
        "epistemic_failed_A2.png": own_copies(failed.state(2).model, 2),
    }
    for name, model in pictures.items():
        render(model, out / name)
        print(out / name, f"{model.n_worlds} worlds")


if __name__ == "__main__":
    main(*sys.argv[1:])
