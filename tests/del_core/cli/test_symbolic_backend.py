"""``del-check`` on knowledge structures, belief structures and SMCDEL input, and the
``--backend`` choice between them and explicit models."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from del_core.cli import main

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
MUDDY = str(EXAMPLES / "muddy3.json")
STRUCTURE = str(EXAMPLES / "muddy3_structure.json")
SANTA = str(EXAMPLES / "secret_santa.smcdel.txt")
COIN = str(EXAMPLES / "coin_belief.json")
FATHER = "m0 | m1 | m2"
NOBODY = "!Kw_c0 m0 & !Kw_c1 m1 & !Kw_c2 m2"


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def write(tmp_path: Path, data: object, name: str = "structure.json") -> str:
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return str(path)


def muddy_structure(n: int) -> dict:
    atoms = [f"m{i}" for i in range(n)]
    return {"format": "knowledge-structure", "agents": [f"c{i}" for i in range(n)],
            "vocabulary": atoms, "law": "true",
            "observables": {f"c{i}": [a for a in atoms if a != f"m{i}"] for i in range(n)},
            "actual": atoms}


FORMULAS = ["K_c0 m0", NOBODY, "C_{c0,c1,c2} (m0 | m1 | m2)", "D_{c0,c1} m2", "E_{c1,c2} m0",
            "[!m0 & m1] K_c2 (m0 & m1)", "<!" + FATHER + ">" + NOBODY]


@pytest.mark.parametrize("steps", [[], ["--announce", FATHER],
                                   ["--announce", FATHER, "--announce", NOBODY]])
def test_every_backend_answers_alike_on_the_muddy_children(capsys, steps):
    outputs = set()
    for model, backend in [(MUDDY, "explicit"), (MUDDY, "symbolic"), (STRUCTURE, "auto"),
                           (STRUCTURE, "explicit"), (STRUCTURE, "symbolic")]:
        status, out, err = run(capsys, model, *FORMULAS, *steps, "--worlds", "--backend",
                               backend)
        assert err == "" and status in (0, 1)
        outputs.add((status, out))
    assert len(outputs) == 1


def test_the_structure_of_the_spec_is_the_muddy_model(capsys):
    status, out, _ = run(capsys, STRUCTURE, "--announce", FATHER, "--announce", NOBODY,
                         "K_c0 m0 & K_c1 m1", "!Kw_c2 m2")
    assert (status, out) == (0, "true\ntrue\n")


def test_a_hundred_children_are_checked_symbolically(capsys, tmp_path):
    path = write(tmp_path, muddy_structure(100))
    father = " | ".join(f"m{i}" for i in range(100))
    nobody = " & ".join(f"!Kw_c{i} m{i}" for i in range(100))
    everyone = " & ".join(f"K_c{i} m{i}" for i in range(100))
    rounds = [arg for _ in range(99) for arg in ("--announce", nobody)]
    status, out, err = run(capsys, path, "--announce", father, *rounds, everyone, nobody)
    assert (status, out, err) == (1, "true\nfalse\n", "")


@pytest.mark.parametrize("option", [["--worlds"], ["--explain"], ["--render", "x.dot"],
                                    ["--minimize"]])
def test_listing_options_refuse_large_structures_naming_the_size(capsys, tmp_path, option):
    path = write(tmp_path, muddy_structure(30))
    if option[0] == "--render":
        option = [option[0], str(tmp_path / option[1])]
    status, out, err = run(capsys, path, "K_c0 m0", *option)
    assert (status, out) == (2, "")
    assert f"{option[0]} needs the worlds listed" in err and "1,073,741,824 worlds" in err
    assert not (tmp_path / "x.dot").exists()


def test_a_large_updated_structure_is_saved_as_a_structure_file(capsys, tmp_path):
    path = write(tmp_path, muddy_structure(30))
    saved = tmp_path / "after.json"
    father = " | ".join(f"m{i}" for i in range(30))
    nobody = " & ".join(f"!Kw_c{i} m{i}" for i in range(30))
    steps = ["--announce", father, "--announce", nobody, "--announce", nobody]
    status, out, _ = run(capsys, path, *steps, "--save-model", str(saved), "K_c0 m0")
    assert (status, out) == (1, "false\n")
    data = json.loads(saved.read_text())
    assert data["format"] == "knowledge-structure" and "worlds" not in data
    again = run(capsys, path, *steps, "--announce", nobody, "E_{c0,c1} (m0 | m1)", "Kw_c5 m5")
    assert run(capsys, str(saved), "--announce", nobody, "E_{c0,c1} (m0 | m1)",
               "Kw_c5 m5") == again


def test_json_of_a_large_structure_has_no_world_list(capsys, tmp_path):
    path = write(tmp_path, muddy_structure(30))
    status, out, _ = run(capsys, path, "K_c0 m1", "--json")
    assert status == 0
    assert json.loads(out) == [{"formula": "K_c0 m1", "holds": True, "worlds": None}]


def test_explain_save_and_render_work_on_small_structures(capsys, tmp_path):
    saved = tmp_path / "after.json"
    picture = tmp_path / "after.dot"
    status, out, err = run(capsys, STRUCTURE, "--announce", FATHER, "K_c0 m0", "--explain",
                           "--save-model", str(saved), "--render", str(picture))
    assert status == 1 and out.startswith("false\n  ") and err == ""
    assert picture.read_text().startswith("digraph")
    status, out, _ = run(capsys, str(saved), "K_c0 m0", "!K_c0 m0", "--worlds")
    assert out == "K_c0 m0\tw100\n!K_c0 m0\tw001 w010 w011 w101 w110 w111\n"


def test_minimize_contracts_a_small_structure(capsys):
    status, out, _ = run(capsys, STRUCTURE, "--announce", FATHER, "--minimize", "K_c0 m0",
                         "--worlds")
    assert (status, out) == (1, "K_c0 m0\tw100\n")


def test_world_of_a_structure_is_named_by_its_bits(capsys):
    assert run(capsys, STRUCTURE, "--world", "w100", "K_c0 !m1")[:2] == (0, "true\n")
    status, _, err = run(capsys, STRUCTURE, "--world", "w1000", "m0")
    assert status == 2 and "no such world 'w1000': worlds are named wbbb" in err


def test_updates_on_structures_match_the_explicit_product(capsys):
    update = str(EXAMPLES / "sally_put.json")
    start = str(EXAMPLES / "sally_start.json")
    outputs = set()
    for backend in ("explicit", "symbolic"):
        status, out, err = run(capsys, start, "--update", update, "--backend", backend,
                               "B_S t", "B_A B_S t", "K_A t", "CB_{A,S} t", "K_S p | B_A !t")
        assert err == ""
        outputs.add((status, out))
    assert len(outputs) == 1


def test_belief_structure_files(capsys):
    status, out, _ = run(capsys, COIN, "!heads & K_a !heads & B_b heads & !K_b heads",
                         "B_b B_a heads", "--worlds")
    assert (status, out) == (0, "!heads & K_a !heads & B_b heads & !K_b heads\tw0\n"
                                "B_b B_a heads\tw0 w1\n")


def test_smcdel_input_answers_its_queries_one_line_each(capsys):
    status, out, err = run(capsys, SANTA)
    assert (status, err) == (0, "")
    assert out == "true\ntrue\ntrue\ntrue\nbob knows that 1\n".replace(
        "bob knows that 1", "K_bob p1\tw100 w101")


def test_smcdel_queries_come_before_the_formulas_of_the_command_line(capsys):
    status, out, _ = run(capsys, SANTA, "K_ann p1 | K_ann !p1", "p3", "--json")
    records = json.loads(out)
    assert [record.get("query") for record in records] == ["TRUE?", "VALID?", "VALID?",
                                                           "VALID?", "WHERE?", None, None]
    assert records[0] == {"query": "TRUE?", "formula": "K_bob p1", "holds": True,
                          "state": ["p1"]}
    assert status == 1 and records[-1]["holds"] is False


@pytest.mark.parametrize(("text", "message"), [
    ("VARS 1 LAW Top OBS a: 1 VALID? [a ! 1] 1", "line 1, column 32: SMCDEL's announcements "
     "to a group"),
    ("VARS 1 LAW Top OBS a: 1 VALID? Forall 1 1", "Boolean quantifiers"),
    ("VARS 1 LAW Top OBS a: 2", "a observes variable 2, which is not in VARS"),
    ("VARS 1 LAW 1 OBS a: 1 TRUE? {} 1", "line 1: TRUE? state w0 does not satisfy the law"),
    ("VARS 1 LAW Top OBS a: 1 VALID? 1 &", "SMCDEL input does not parse"),
    ("VARS 1,1 LAW Top OBS a: 1", "variable 1 listed twice"),
])
def test_bad_smcdel_input_is_a_clear_error(capsys, tmp_path, text, message):
    path = write(tmp_path, text, "bad.smcdel.txt")
    status, out, err = run(capsys, path)
    assert (status, out) == (2, "")
    assert err.startswith(f"del-check: {path}: ") and message in err


@pytest.mark.parametrize(("change", "message"), [
    ({"vocabulary": ["m0", "m0"]}, "vocabulary[1]: atom 'm0' listed twice (also at "
     "vocabulary[0])"),
    ({"observables": {"c0": ["m9"], "c1": [], "c2": []}}, "observables.c0[0]: atom 'm9' is "
     "not in the vocabulary"),
    ({"actual": ["x"]}, "actual[0]: atom 'x' is not in the vocabulary"),
    ({"law": "m0 &"}, "law: formula 'm0 &' does not parse"),
    ({"law": "m0 & !m0"}, "law: m0 & !m0 is unsatisfiable"),
    ({"law": "!m0"}, "actual: the state where exactly ['m0', 'm1', 'm2'] hold does not "
     "satisfy the law"),
    ({"law": "K_c0 m0"}, "law: K_c0 m0 is not Boolean"),
    ({"law": "z"}, "law: atom 'z' is not in the vocabulary"),
    ({"observables": {"c0": []}}, "observables: agent 'c1' has no observable"),
    ({"observables": {"c0": [], "c1": [], "c2": [], "c9": []}}, "observables.c9: unknown agent"),
    ({"relations": {}}, "relations: unknown key"),
    ({"format": "structure"}, "format: expected one of 'knowledge-structure', "
     "'belief-structure', got 'structure'"),
])
def test_bad_structure_files_name_the_place(capsys, tmp_path, change, message):
    path = write(tmp_path, muddy_structure(3) | change)
    status, out, err = run(capsys, path, "m0")
    assert (status, out) == (2, "")
    assert err.startswith(f"del-check: {path}: ") and message in err, err
    assert err.count(str(path)) == 1, err  # named once


def test_a_huge_atom_name_in_a_structure_file_is_shortened_in_the_error(capsys, tmp_path):
    path = write(tmp_path, muddy_structure(3) | {"observables": {
        "c0": ["x" * 1_000_000], "c1": ["m0"], "c2": ["m0"]}})
    status, out, err = run(capsys, path, "m0")
    assert (status, out) == (2, "")
    assert "is not in the vocabulary" in err and len(err) < 300


def test_explicit_backend_on_a_huge_structure_names_the_budget(capsys, tmp_path):
    path = write(tmp_path, muddy_structure(40))
    status, out, err = run(capsys, path, "m0", "--backend", "explicit")
    assert (status, out) == (2, "")
    assert "1,099,511,627,776 worlds: over the size budget" in err and "symbolic backend" in err


def test_the_installed_command_reads_structures_from_standard_input():
    text = (EXAMPLES / "muddy3_structure.json").read_text()
    result = subprocess.run([sys.executable, "-m", "del_core", "-", "K_c0 m1", "--backend",
                             "symbolic"], input=text, capture_output=True, text=True,
                            check=False)
    assert (result.returncode, result.stdout, result.stderr) == (0, "true\n", "")


PEEK = str(Path(__file__).parents[3] / "examples" / "peek_c1.json")
PEEK_FORMULAS = ("K_c1 m1", "K_c0 (Kw_c1 m1)", "K_c2 m1", "C_{c0,c2} (Kw_c1 m1)", "K_c0 m0")


@pytest.mark.parametrize("backend", ["auto", "explicit", "symbolic"])
def test_a_symbolic_event_model_updates_either_backend_alike(capsys, backend):
    status, out, err = run(capsys, STRUCTURE, "--backend", backend, "--update", PEEK,
                           *PEEK_FORMULAS)
    assert (status, out, err) == (1, "true\ntrue\ntrue\ntrue\nfalse\n", "")


def test_a_symbolic_event_model_is_not_named_in_formulas(capsys):
    status, _, err = run(capsys, STRUCTURE, "--events", f"P={PEEK}", "K_c0 m0")
    assert status == 2 and "have no names for [E:e] to use (apply it with --update FILE)" in err
    status, _, err = run(capsys, STRUCTURE, "--update", f"{PEEK}:x1", "K_c0 m0")
    assert status == 2 and "its designated formula chooses them" in err


def test_a_bad_symbolic_event_model_names_the_file_and_place(capsys, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "knowledge-transformer", "agents": ["c0"],
                               "event_vocabulary": ["x"], "law": "K_c0 x",
                               "observables": {"c0": []}}))
    status, out, err = run(capsys, STRUCTURE, "--update", str(bad), "m0")
    assert (status, out) == (2, "")
    assert "bad.json: law: event atom 'x' inside K_c0 x" in err
