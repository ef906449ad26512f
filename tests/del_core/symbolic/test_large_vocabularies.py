"""Large vocabularies: counted exactly, refused over the limit before CUDD is asked (the limit
named, a flag to raise it), and an explicit model's file imports nothing symbolic."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from del_core.budget import MAX_VOCABULARY
from del_core.cli import main
from del_core.errors import ModelError
from del_core.io.smcdel import smcdel_from_text
from del_core.io.structures import structure_file_from_dict
from del_core.symbolic.counting import count_states
from del_core.symbolic.manager import manager
from del_core.symbolic.structures import KnowledgeStructure


def structure(atoms: int) -> dict:
    names = [f"p{i}" for i in range(atoms)]
    return {"format": "knowledge-structure", "agents": ["a", "b"], "vocabulary": names,
            "law": " | ".join(names[:50]), "observables": {"a": names[: atoms // 2],
                                                           "b": names[atoms // 2:]},
            "actual": names[:3]}


def test_worlds_are_counted_exactly_past_two_to_the_1023():
    names = [f"p{i}" for i in range(3000)]
    big = KnowledgeStructure(names, "p0 | p1", {"a": names[:10]}, actual=["p0"])
    assert big.n_worlds == 3 * 2 ** 2998 and big.size == big.n_worlds
    assert "about 2^2999" in repr(big)
    assert count_states(manager().false, names) == 0


def test_a_structure_of_3000_atoms_is_checked_not_an_internal_error(tmp_path, capsys):
    path = tmp_path / "big.json"
    path.write_text(json.dumps(structure(3000)))
    assert main([str(path), "K_a p0", "K_b p0"]) == 1
    assert capsys.readouterr().out == "true\nfalse\n"


def test_a_vocabulary_over_the_limit_is_refused_with_the_limit_and_the_flag(tmp_path, capsys):
    data = structure(MAX_VOCABULARY + 1)
    with pytest.raises(ModelError, match=r"^big.json: vocabulary: 20,001 atoms, more than the "
                       r"limit of 20,000 \(each atom is two BDD variables; del-check "
                       r"--max-vocabulary N, or max_vocabulary=N, raises it\)$"):
        structure_file_from_dict(data, source="big.json")
    small = structure(40)
    with pytest.raises(ModelError, match="40 atoms, more than the limit of 30"):
        structure_file_from_dict(small, max_vocabulary=30)
    assert structure_file_from_dict(small, max_vocabulary=40).structure.n_worlds > 0
    path = tmp_path / "small.json"
    path.write_text(json.dumps(small))
    assert main([str(path), "--max-vocabulary", "30", "K_a p0"]) == 2
    assert "40 atoms, more than the limit of 30" in capsys.readouterr().err
    assert main([str(path), "--max-vocabulary", "40", "K_a p0"]) == 0
    assert main([str(path), "--max-vocabulary", "0", "K_a p0"]) == 2
    assert "positive whole number of atoms" in capsys.readouterr().err


def test_smcdel_input_over_the_limit_is_refused_at_vars():
    text = "VARS " + ",".join(str(i) for i in range(1, 41)) + "\nLAW Top\nOBS alice: 1\n"
    with pytest.raises(ModelError, match=r"^s.txt: VARS: 40 atoms, more than the limit of 39"):
        smcdel_from_text(text, source="s.txt", max_vocabulary=39)
    assert smcdel_from_text(text, source="s.txt", max_vocabulary=40).structure.n_worlds == 2**40


def _modules_after(arguments: list[str], prefixes: tuple[str, ...] = ("dd", "networkx")
                   ) -> list[str]:
    code = ("import json, sys\nfrom del_core.cli import main\nmain(" + repr(arguments) + ")\n"
            "print(json.dumps(sorted(m for m in sys.modules if m.startswith(" + repr(prefixes)
            + ") or m.startswith('del_core.symbolic') or m in ("
            "'del_core.io.structures', 'del_core.io.smcdel'))))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    return json.loads(result.stdout.splitlines()[-1])


def test_an_explicit_model_file_imports_nothing_of_the_symbolic_backend():
    assert _modules_after(["examples/muddy3.json", "m0"]) == []


def test_a_structure_file_imports_dd_without_networkx_and_networkx_still_works():
    loaded = _modules_after(["examples/muddy3_structure.json", "m0"])
    assert "dd.cudd" in loaded and "del_core.io.structures" in loaded
    assert not any(name.startswith("networkx") for name in loaded)
    code = ("import del_core.symbolic, networkx, del_core.convert\n"
            "from del_core import load_model\n"
            "print(del_core.convert.to_networkx(load_model('examples/muddy3.json')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_checking_and_updating_a_structure_file_imports_no_numpy():
    loaded = _modules_after(["examples/muddy3_structure.json", "--update",
                             "examples/peek_c1.json", "--announce", "m0 | m1 | m2", "K_c1 m1"],
                            prefixes=("numpy", "dd"))
    assert "del_core.symbolic.transformer_product" in loaded
    assert not any(name == "numpy" or name.startswith("numpy.") for name in loaded)


def test_hidden_variables_count_toward_the_limit():
    data = {"format": "knowledge-structure", "agents": ["a"], "vocabulary": ["p", "q"],
            "hidden": ["h0", "h1"], "law": "true", "observables": {"a": []}}
    with pytest.raises(ModelError, match=r"^s.json: hidden: 4 atoms and hidden variables, "
                       r"more than the limit of 3"):
        structure_file_from_dict(data, source="s.json", max_vocabulary=3)
