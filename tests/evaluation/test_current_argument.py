"""`--current NORTH EAST` is one form in every command that takes a water current, negatives included."""
from __future__ import annotations

import argparse
import importlib

import pytest

from seaslug.cli import SUBCOMMANDS

COMMANDS_WITH_CURRENT = ["sim", "sitl", "evaluate", "sweep"]


def _parser(command: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=f"seaslug {command}")
    importlib.import_module(SUBCOMMANDS[command][0]).configure(parser)
    return parser


@pytest.mark.parametrize("command", COMMANDS_WITH_CURRENT)
@pytest.mark.parametrize("values, expected", [(["-0.2", "0.1"], (-0.2, 0.1)), (["0.3", "-.5"], (0.3, -0.5)),
                                              (["-1", "-2"], (-1.0, -2.0))])
def test_negative_currents_are_read_as_numbers(command, values, expected):
    assert tuple(_parser(command).parse_args(["--current", *values]).current) == expected


@pytest.mark.parametrize("command", COMMANDS_WITH_CURRENT)
@pytest.mark.parametrize("values, words", [(["0.2,-0.1", "0"], "give north and east as two numbers"),
                                           (["nan", "0"], "not a finite number"), (["0.1"], "expected 2 arguments")])
def test_a_malformed_current_is_refused_in_one_line(command, values, words, capsys):
    with pytest.raises(SystemExit) as exited:
        _parser(command).parse_args(["--current", *values])
    assert exited.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert words in error
