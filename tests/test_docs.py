"""The README's and the docs' examples run and print what they say they print."""

from __future__ import annotations

import doctest
import re
import runpy
import shlex
import shutil
from pathlib import Path

import pytest

from del_core.cli import main as del_check
from del_core.cli_plan import main as del_plan
from epiplan.cli import main as epiplan_main

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _sandbox(tmp_path: Path) -> Path:
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    return tmp_path


def _shell_sessions(text: str) -> list[list[tuple[str, list[str]]]]:
    """Indented ``$ command`` blocks: each a list of (command, expected output lines)."""
    sessions: list[list[tuple[str, list[str]]]] = []
    current: list[tuple[str, list[str]]] | None = None
    for line in text.splitlines():
        if line.startswith("    $ "):
            if current is None:
                current = []
                sessions.append(current)
            current.append((line[6:], []))
        elif line.startswith("    ") and current:
            current[-1][1].append(line[4:])
        elif not line.strip() and current:
            continue
        else:
            current = None
    return sessions


COMMANDS = {"del-check": del_check, "del-plan": del_plan}
"""The commands whose shell examples run; del-plan's lines may hold ``...`` where its search
statistics give timings."""


def _matches(lines: list[str], expected: list[str]) -> bool:
    """Whether the lines are the expected ones, ``...`` in an expected line matching anything."""
    return len(lines) == len(expected) and all(
        re.fullmatch(".*".join(map(re.escape, want.split("..."))), line)
        for line, want in zip(lines, expected, strict=True))


def _run_session(session: list[tuple[str, list[str]]], root: Path, capsys, monkeypatch) -> int:
    checked = 0
    status = 0
    monkeypatch.chdir(root)
    for command, expected in session:
        words = shlex.split(command)
        if words[:1] == ["cd"]:
            monkeypatch.chdir(Path.cwd() / words[1])
            continue
        if words == ["echo", "$?"]:
            assert expected == [str(status)]
            continue
        if words[0] not in COMMANDS or not Path(words[1]).exists():
            continue  # illustrative: refers to a file the docs do not ship
        status = COMMANDS[words[0]](words[1:])
        captured = capsys.readouterr()
        lines = (captured.out + captured.err).splitlines()
        if words[0] == "del-check":
            assert lines == expected, command
        else:
            assert _matches(lines, expected), (command, lines)
        checked += 1
    return checked


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_shell_examples(page, tmp_path, capsys, monkeypatch):
    root = _sandbox(tmp_path)
    for session in _shell_sessions(page.read_text()):
        _run_session(session, root, capsys, monkeypatch)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_python_blocks_run(page, tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.DOTALL)
    root = _sandbox(tmp_path)
    monkeypatch.chdir(root)
    namespace: dict[str, object] = {}  # the blocks of one page form one session
    for index, block in enumerate(blocks):
        if block.lstrip().startswith(">>>"):
            test = doctest.DocTestParser().get_doctest(block, namespace, f"{page.name}[{index}]",
                                                       str(page), 0)
            runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
            runner.run(test, clear_globs=False)
            namespace = test.globs
            assert runner.summarize(verbose=False).failed == 0, f"{page.name} block {index}"
            continue
        script = root / f"block{index}.py"
        script.write_text(block)
        namespace = runpy.run_path(str(script), init_globals=namespace, run_name="__main__")


def test_readme_main_command_prints_what_it_shows(capsys, monkeypatch, tmp_path):
    """The README's first command: the demo (run in a scratch folder, where it leaves its
    pictures) and the formula check, printing exactly the block shown below it; the demo's
    part is also the session shown in docs/getting-started.md."""
    text = (ROOT / "README.md").read_text()
    command = re.search(r"```sh\n(pip install '\.\[planner\]' && epiplan demo && del-check .*?)"
                        r"\n```", text).group(1)
    shown = re.search(re.escape(command) + r"\n```\n\n```text\n(.*?)```", text,
                      flags=re.DOTALL).group(1)
    words = shlex.split(command.split(" && ", 2)[2])
    monkeypatch.chdir(tmp_path)
    assert epiplan_main(["demo"]) == 0
    assert (tmp_path / "epiplan-demo" / "coverage.png").is_file()
    demo = capsys.readouterr().out
    # The getting-started page shows the same run as a session of its own.
    sessions = _shell_sessions((ROOT / "docs" / "getting-started.md").read_text())
    (expected,) = [lines for session in sessions for command, lines in session
                   if command == "epiplan demo"]
    assert expected == demo.splitlines()
    monkeypatch.chdir(ROOT)
    assert del_check(words[1:]) == 0
    assert demo + capsys.readouterr().out == shown


@pytest.mark.parametrize(("page", "least"), [("cli.md", 5), ("getting-started.md", 2),
                                             ("language.md", 2), ("planning.md", 2)])
def test_the_shell_examples_are_really_checked(page, least, tmp_path, capsys, monkeypatch):
    """Guard against a parser change that silently skips every example."""
    root = _sandbox(tmp_path)
    sessions = _shell_sessions((ROOT / "docs" / page).read_text())
    assert sum(_run_session(s, root, capsys, monkeypatch) for s in sessions) >= least
