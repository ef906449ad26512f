"""del-check on hostile input: special files never hang or fill memory, models never outgrow
the size budget, outputs are written all or nothing to regular files only, and messages stay
one readable line. Each case is a reproducer of a failure found by an adversarial run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from del_core.cli import main

ROOT = Path(__file__).resolve().parents[3]
MUDDY = str(ROOT / "examples" / "muddy3.json")
PUT = str(ROOT / "examples" / "sally_put.json")
START = str(ROOT / "examples" / "sally_start.json")
TIMEOUT = 20  # seconds: far more than any case needs, far less than a hang


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def _refused(capsys, *argv: str) -> str:
    """The one-line message of a run that must fail with status 2 and print nothing."""
    status, out, err = _run(capsys, *argv)
    assert (status, out) == (2, ""), err
    assert err.startswith("del-check: ") and "Traceback" not in err
    return err


def _process(*argv: str, **options) -> subprocess.CompletedProcess[str]:
    """del-check as its own process (what a hang or a signal would take down)."""
    streams = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE} | options
    return subprocess.run([sys.executable, "-m", "del_core", *argv], text=True,
                          timeout=TIMEOUT, check=False, cwd=ROOT, **streams)


# -- 1. special files as inputs ------------------------------------------------------------------


def test_a_named_pipe_without_writer_is_an_error_at_once(tmp_path):
    pipe = tmp_path / "p.json"
    os.mkfifo(pipe)
    result = _process(str(pipe), "true")  # timeout: a hang fails the test, it does not hang it
    assert (result.returncode, result.stdout) == (2, "")
    assert f"{pipe}: cannot read the file: it is a pipe and nothing writes to it" in result.stderr


def test_a_named_pipe_with_a_waiting_writer_is_read(tmp_path):
    pipe = tmp_path / "p.json"
    os.mkfifo(pipe)
    with open(MUDDY, "rb") as source:  # the writer waits in open() until a reader comes
        writer = subprocess.Popen(["sh", "-c", f"cat > '{pipe}'"], stdin=source)
    try:
        result = _process(str(pipe), "m0")
    finally:
        writer.kill()
        writer.wait()
    assert (result.returncode, result.stdout, result.stderr) == (0, "true\n", "")


def test_a_pipe_that_delivers_is_read(capsys):
    text = Path(MUDDY).read_bytes()
    reading, writing = os.pipe()

    def deliver_late() -> None:  # the reader opens the pipe before anything is written
        with open(writing, "wb") as stream:
            threading.Event().wait(0.2)
            stream.write(text)

    writer = threading.Thread(target=deliver_late)
    writer.start()
    try:
        status, out, err = _run(capsys, f"/dev/fd/{reading}", "m0", "K_c0 m0")
    finally:
        writer.join()
        os.close(reading)
    assert (status, out, err) == (1, "true\nfalse\n", "")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("role", ["MODEL", "--update", "--events"])
def test_a_link_to_a_device_is_refused_before_it_is_read(capsys, tmp_path, device, role):
    link = tmp_path / "m.json"
    link.symlink_to(device)
    argv = {"MODEL": [str(link), "true"], "--update": [START, "--update", str(link), "true"],
            "--events": [START, "--events", f"E={link}", "true"]}[role]
    err = _refused(capsys, *argv)
    assert f"{link}: cannot read the file: it is a character device, not a file or a pipe" in err


def test_standard_input_from_a_device_is_refused():
    with open("/dev/zero", "rb") as zeros:
        result = _process("-", "true", stdin=zeros)
    assert result.returncode == 2
    assert "<stdin>: cannot read the file: standard input is a character device" in result.stderr


def test_an_endless_standard_input_stops_at_the_size_limit(capsys, monkeypatch):
    class Endless:
        """A pipe that never ends (``yes | del-check -``)."""

        def read(self, size: int) -> bytes:
            return b" " * size

    monkeypatch.setattr("sys.stdin", Endless())
    err = _refused(capsys, "-", "true", "--max-input-size", "1M")
    assert "<stdin>: cannot read the file: more than the input size limit of 1 MiB " \
           "(--max-input-size raises the limit)" in err


def test_a_file_over_the_size_limit_is_refused_before_it_is_read(capsys):
    err = _refused(capsys, MUDDY, "true", "--max-input-size", "100")
    assert f"{MUDDY}: cannot read the file: 908 bytes, more than the input size limit of " \
           "100 bytes" in err
    assert _run(capsys, MUDDY, "m0", "--max-input-size", "1K")[:2] == (0, "true\n")


def test_the_size_limit_option_is_checked(capsys):
    status, out, err = _run(capsys, MUDDY, "true", "--max-input-size", "lots")
    assert (status, out) == (2, "")
    assert "--max-input-size: expected a size in bytes, such as 300M or 2G, not 'lots'" in err


# -- 2. the size budget ------------------------------------------------------------------------


def _doubling_model(path: Path) -> Path:
    """4 worlds, 8 relation entries, and an event model E of two events that agent a cannot
    tell apart: each [E] doubles the worlds and multiplies the relation entries by four."""
    edges = [[f"w{i}", f"w{j}"] for block in ((0, 1), (2, 3)) for i in block for j in block]
    path.write_text(json.dumps({
        "agents": ["a"],
        "worlds": {"w0": ["p"], "w1": [], "w2": ["p"], "w3": []},
        "relations": {"a": {"edges": edges}},
        "designated": ["w0"],
        "event_models": {"E": {
            "agents": ["a"], "events": {"e0": {"pre": "true"}, "e1": {"pre": "true"}},
            "relations": {"a": {"partition": [["e0", "e1"]]}}, "designated": ["e0", "e1"]}},
    }))
    return path


def test_a_chain_of_updates_stops_at_the_budget_naming_the_step_and_the_size(capsys,
                                                                            tmp_path):
    model = _doubling_model(tmp_path / "doubling.json")
    chain = "[E]" * 14 + "p"
    # 100,000 worlds allow 2,000,000 relation entries: depth 8 has 524,288, depth 9 would
    # have 4 * 2^9 = 2,048 worlds and 8 * 4^9 = 2,097,152 entries.
    err = _refused(capsys, str(model), chain, "--max-worlds", "100000")
    assert err == (f"del-check: formula 1 ('{chain}'): [E] at nesting depth 9 (the product with "
                   "event model 'E') would have 2,048 worlds and 2,097,152 relation entries: "
                   "over the size budget of 2,000,000 relation entries (--max-worlds N raises "
                   "the budget: N worlds allow 20 N relation entries)\n")
    within = _run(capsys, str(model), "[E]" * 8 + "K_a p", "--max-worlds", "100000")
    assert within[:2] == (1, "false\n")


def test_an_update_step_over_the_budget_names_the_step(capsys, tmp_path):
    events = tmp_path / "coin.json"
    events.write_text(json.dumps({
        "agents": ["c0", "c1", "c2"], "events": {"h": {}, "t": {}},
        "relations": {agent: {"partition": [["h", "t"]]} for agent in ("c0", "c1", "c2")},
        "designated": ["h"]}))
    assert _run(capsys, MUDDY, "--update", str(events), "m0", "--max-worlds", "16")[0] == 0
    err = _refused(capsys, MUDDY, "--update", str(events), "--update", str(events), "m0",
                   "--max-worlds", "16")
    assert err == (f"del-check: --update {events} (step 2): the product update would have 32 "
                   "worlds: over the size budget of 16 worlds (--max-worlds N raises the "
                   "budget)\n")


def test_a_file_whose_dense_valuation_would_need_10_gb_is_refused_up_front(capsys, tmp_path):
    # 100,000 worlds, one atom each: 2.9 MB of JSON, 10^10 valuation entries as a dense matrix.
    names = [f"w{i}" for i in range(100_000)]
    path = tmp_path / "dense.json"
    path.write_text(json.dumps({
        "agents": ["a"], "worlds": {name: [f"p{i}"] for i, name in enumerate(names)},
        "relations": {"a": {"partition": [names]}}, "designated": ["w0"]}))
    err = _refused(capsys, str(path), "p0")
    assert err == (f"del-check: {path}: worlds: the model would have 100,000 worlds x 100,000 "
                   "atoms = 10,000,000,000 valuation entries (10.0 GB as a dense matrix): over "
                   "the size budget of 1,000,000,000 valuation entries (--max-worlds N raises "
                   "the budget: N worlds allow 100 N valuation entries)\n")


def test_the_budget_option_is_checked(capsys):
    status, out, err = _run(capsys, MUDDY, "true", "--max-worlds", "0")
    assert (status, out) == (2, "")
    assert "--max-worlds: expected a positive whole number of worlds, not '0'" in err


# -- 3. many atoms -------------------------------------------------------------------------------


def test_a_hundred_thousand_distinct_atoms_load(capsys, tmp_path):
    worlds = {f"w{i}": [f"p{j}" for j in range(i, 100_000, 100)] for i in range(100)}
    path = tmp_path / "atoms.json"
    path.write_text(json.dumps({"agents": ["a"], "worlds": worlds,
                                "relations": {"a": {"partition": [list(worlds)]}},
                                "designated": ["w7"]}))
    status, out, _ = _run(capsys, str(path), "p99907", "p99908", "!K_a !p5")
    assert (status, out) == (1, "true\nfalse\ntrue\n")


# -- 4. to 6. outputs ------------------------------------------------------------------------------


def test_an_unreplaceable_second_target_leaves_the_first_untouched(capsys, tmp_path):
    saved, picture = tmp_path / "a.json", tmp_path / "b.dot"
    saved.write_text("old model")
    picture.mkdir()
    (picture / "inside").write_text("keeps the folder from being replaced")
    err = _refused(capsys, MUDDY, "m0", "--save-model", str(saved), "--render", str(picture))
    assert err == f"del-check: {picture}: cannot write the file: it is a folder, not a regular " \
                  "file\n"
    assert saved.read_text() == "old model"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["a.json", "b.dot"]


def test_a_second_rename_that_fails_puts_the_first_target_back(capsys, tmp_path, monkeypatch):
    saved, picture = tmp_path / "a.json", tmp_path / "b.dot"
    saved.write_text("old model")
    real_replace = os.replace

    def replace(source, destination):
        if Path(destination) == picture:
            raise PermissionError(1, "Operation not permitted")
        real_replace(source, destination)

    monkeypatch.setattr(os, "replace", replace)
    err = _refused(capsys, MUDDY, "m0", "--save-model", str(saved), "--render", str(picture))
    assert err == f"del-check: {picture}: cannot write the file: Operation not permitted\n"
    assert saved.read_text() == "old model"
    assert [path.name for path in tmp_path.iterdir()] == ["a.json"]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
def test_a_device_target_is_refused_and_kept(capsys):
    err = _refused(capsys, MUDDY, "m0", "--save-model", "/dev/full")
    assert err == "del-check: /dev/full: cannot write the file: it is a character device, " \
                  "not a regular file\n"
    assert Path("/dev/full").is_char_device()


def test_a_link_to_a_device_or_a_pipe_is_refused(capsys, tmp_path):
    (tmp_path / "null.json").symlink_to("/dev/null")
    os.mkfifo(tmp_path / "pipe.dot")
    err = _refused(capsys, MUDDY, "m0", "--save-model", str(tmp_path / "null.json"))
    assert "null.json: cannot write the file: it is a character device" in err
    err = _refused(capsys, MUDDY, "m0", "--render", str(tmp_path / "pipe.dot"))
    assert "pipe.dot: cannot write the file: it is a named pipe, not a regular file" in err
    assert Path("/dev/null").is_char_device() and (tmp_path / "null.json").is_symlink()


def test_a_link_target_writes_the_file_it_names(capsys, tmp_path):
    real, link = tmp_path / "real.json", tmp_path / "link.json"
    real.write_text("old")
    link.symlink_to(real.name)
    assert _run(capsys, MUDDY, "m0", "--save-model", str(link))[:2] == (0, "true\n")
    assert link.is_symlink() and json.loads(real.read_text())["designated"] == ["w110"]
    assert sorted(path.name for path in tmp_path.iterdir()) == ["link.json", "real.json"]


@pytest.mark.parametrize("second", ["same", "link"])
def test_the_same_file_twice_is_refused(capsys, tmp_path, second):
    target = tmp_path / "m.dot"
    other = target
    if second == "link":
        other = tmp_path / "other.dot"
        other.symlink_to(target.name)
    err = _refused(capsys, MUDDY, "m0", "--save-model", str(target), "--render", str(other))
    reason = "it is named twice" if second == "same" else f"it is the same file as {target}"
    assert err == f"del-check: {other}: cannot write the file: {reason}\n"
    assert not target.exists()


def test_a_long_legal_file_name_is_written(capsys, tmp_path):
    name = "m" * 216 + ".json"  # 221 characters, legal where names may have 255
    assert _run(capsys, MUDDY, "m0", "--save-model", str(tmp_path / name))[:2] == (0, "true\n")
    assert [path.name for path in tmp_path.iterdir()] == [name]


# -- 7. messages -------------------------------------------------------------------------------


def test_a_long_formula_is_quoted_around_the_error(capsys):
    formula = "p & " * 25_000 + ")" + " & q" * 25_000
    err = _refused(capsys, MUDDY, formula)
    first = err.splitlines()[0]
    assert len(err) < 400 and len(first) < 200
    assert first.startswith("del-check: formula 1 ('...& p & p") and "p & ) & q" in first
    assert "q & q ...'): line 1, column 100001: expected a formula after '&', found ')'" in first


def test_control_characters_are_escaped_under_a_caret_that_still_points(capsys):
    err = _refused(capsys, MUDDY, "p & \x1b[31mred\x1b[0m & (")
    assert "\x1b" not in err
    context, caret = err.splitlines()[1:3]
    assert context == "  p & \\x1b[31mred\\x1b[0m & ("
    assert caret.index("^") == context.index("\\x1b")


def test_a_long_announcement_and_its_failure_are_shortened(capsys):
    formula = " & ".join(["m2"] * 20_000)
    err = _refused(capsys, MUDDY, "--announce", formula, "m0")
    assert len(err) < 400 and "cannot announce m2 & m2" in err and " ... " in err


def test_a_long_precondition_is_shortened(capsys, tmp_path):
    events = tmp_path / "e.json"
    events.write_text(json.dumps({
        "agents": ["c0", "c1", "c2"], "events": {"e": {"pre": " & ".join(["m2"] * 20_000)}},
        "relations": {agent: {"partition": [["e"]]} for agent in ("c0", "c1", "c2")},
        "designated": ["e"]}))
    err = _refused(capsys, MUDDY, "--update", str(events), "m0")
    assert len(err) < 400 and "the precondition of 'e' (m2 & m2" in err


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
@pytest.mark.parametrize("extra", [[], ["--save-model", "-"]])
def test_a_failing_standard_output_is_named(extra):
    with open("/dev/full", "w") as full:
        result = _process(MUDDY, "m0", *extra, stdout=full, stderr=subprocess.PIPE)
    assert result.returncode == 2
    assert result.stderr == "del-check: cannot write to standard output: No space left on " \
                            "device\n"


def test_a_closed_pipe_on_standard_output_is_named(capsys, monkeypatch):
    class Closed:
        def write(self, text: str) -> int:
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self) -> None:
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr("sys.stdout", Closed())
    assert main([MUDDY, "m0"]) == 2
    assert capsys.readouterr().err == "del-check: cannot write to standard output: Broken pipe\n"
