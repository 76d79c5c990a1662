"""Help reads as a user expects: flags shown as flags, arguments in one style."""

import re

import pytest

from arsim.cli import main

COMMANDS = [["fuel"], ["simulate"], ["paper"], ["export"], ["report"], ["sweep", "run"],
            ["sweep", "init"], ["sweep", "case"], ["sweep-summary"], ["procedure", "check"],
            ["procedure", "show"], ["procedure", "export"], []]  # fmt: skip


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: " ".join(c) or "arsim")
def test_help_shows_flags_as_flags_and_arguments_in_capitals(
    command: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        main([*command, "--help"])
    assert stop.value.code in (0, None)
    text = capsys.readouterr().out
    assert "<bool>" not in text  # typer 0.29 prints it beside --help and every flag
    usage = re.search(r"Usage: arsim[^\n]*", text)
    assert usage is not None
    for name in re.findall(r"\{([^}]*)\}", usage.group(0)):
        assert name == name.upper(), usage.group(0)


@pytest.mark.parametrize("command", [["simulate"], ["paper"], ["export", "d"], ["report", "d"]])
def test_every_output_takes_o_and_out(
    command: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    text = capsys.readouterr().out
    assert "--out" in text and "-o" in text


def test_the_cli_starts_without_numpy_pandas_or_scipy() -> None:
    """`arsim --help` stays quick: each command imports its heavy modules when it runs."""
    import subprocess
    import sys

    code = (
        "import sys, arsim.cli; heavy = {'numpy', 'pandas', 'scipy', 'matplotlib', 'pyBADA'}"
        "; print(sorted(heavy & set(sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
