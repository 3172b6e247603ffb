"""Help that teaches: --version, examples at the end of every subcommand's help (the first
of each is run here), and shell completion."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest

import excavator
from excavator.cli import main
from excavator.cli.registry import ROOMS, commands

COMMANDS = commands()


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"excavator {excavator.__version__}"


def test_every_command_is_one_record_of_its_room():
    """Each command's arguments, run function and examples sit in one record, in the module of
    its room, and the registry lists each command once."""
    from importlib import import_module

    names = [c.name for _, module in ROOMS for c in import_module(module).COMMANDS]
    assert len(names) == len(set(names)) == len(COMMANDS)
    for _, module in ROOMS:
        for command in import_module(module).COMMANDS:
            assert command.run.__module__ == module
            assert command.examples[0].startswith("excavator ") and len(command.examples) <= 3
            assert callable(command.arguments) and command.summary


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_subcommands_help_ends_with_an_example_that_runs(command, capsys, tmp_path):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = capsys.readouterr().out
    examples = text[text.index("examples:") :].splitlines()[1:]
    assert 1 <= len(examples) <= 3 and examples[0].strip() == COMMANDS[command].examples[0]
    python = f"{sys.executable} -m excavator"
    shell = re.sub(
        r"(^|&& |\| )excavator\b", lambda m: m.group(1) + python, COMMANDS[command].examples[0]
    )
    shell = shell.replace("python -c", f"{sys.executable} -c")
    result = subprocess.run(
        ["bash", "-o", "pipefail", "-c", shell],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_shell_completion_completes_commands_and_options(tmp_path):
    answers = tmp_path / "completions.txt"
    for line, expected in (
        ("excavator fo", "forces"),
        ("excavator forces --li", "--linkage-masses"),
    ):
        env = {
            **os.environ,
            "_ARGCOMPLETE": "1",
            "COMP_LINE": line,
            "COMP_POINT": str(len(line)),
            "_ARGCOMPLETE_STDOUT_FILENAME": str(answers),
        }
        subprocess.run(
            [sys.executable, "-m", "excavator"], env=env, check=True, timeout=60, pass_fds=()
        )
        assert expected in answers.read_text(encoding="utf-8").split()
    for shell in ("bash", "zsh"):
        script = subprocess.run(
            [sys.executable, "-m", "excavator", "completion", shell],
            capture_output=True,
            text=True,
            check=True,
            timeout=60,
        ).stdout
        assert "excavator" in script and len(script) > 500


@pytest.mark.parametrize("argv", [[], ["help"]])
def test_a_bare_excavator_and_help_list_the_commands_by_what_they_are_for(argv, capsys):
    from importlib import import_module

    assert main(argv) == 0
    out = capsys.readouterr().out
    for title, module in ROOMS:
        assert f"\n{title}:\n" in out
        for command in import_module(module).COMMANDS:
            assert f"  {command.name} " in out and command.summary in out


def _typos(name: str) -> list[str]:
    """The name with its last letter dropped, and with each pair of adjacent letters swapped."""
    swaps = [name[:i] + name[i + 1] + name[i] + name[i + 2 :] for i in range(len(name) - 1)]
    return [t for t in {name[:-1], *swaps} if t != name and t not in COMMANDS]


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_a_typo_of_a_command_suggests_it(command, capsys):
    for typo in _typos(command):
        assert main([typo]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("excavator: error: unknown command")
        suggested = err.split("did you mean ", 1)[1].split("?")[0].split(" or ")
        assert command in suggested, (typo, err)


def test_a_typo_of_an_option_suggests_it_and_errors_name_the_command(capsys, tmp_path):
    assert main(["forces", "--samles", "5"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "excavator forces: error: unrecognised argument '--samles'; did you mean --samples?\n"
    )
    assert main(["forces", "--params", str(tmp_path / "missing.yaml")]) == 2
    assert capsys.readouterr().err.startswith("excavator forces: error: ")


def test_a_commands_help_opens_with_what_it_does(capsys):
    with pytest.raises(SystemExit):
        main(["weigh", "--help"])
    out = capsys.readouterr().out
    assert "\nThe payload of each bucket cycle of a log.\n" in out
