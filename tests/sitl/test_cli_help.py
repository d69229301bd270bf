"""Every option of every `seaslug` command says what it does and what happens when it is left out."""
from __future__ import annotations

import argparse
import importlib
import subprocess
import sys

import pytest

from seaslug.cli import SUBCOMMANDS, build_parser

FLAGS = (argparse._StoreTrueAction, argparse._StoreFalseAction, argparse._HelpAction, argparse._VersionAction,
         argparse._CountAction)


def _parsers(parser: argparse.ArgumentParser, path: str):
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, child in action.choices.items():
                yield from _parsers(child, f"{path} {name}")


def _command_parsers():
    for name, (module_name, help_text) in SUBCOMMANDS.items():
        parser = argparse.ArgumentParser(prog=f"seaslug {name}", description=help_text)
        importlib.import_module(module_name).configure(parser)
        yield from _parsers(parser, f"seaslug {name}")


def _problems(path: str, parser: argparse.ArgumentParser) -> list[str]:
    problems = []
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        name = "/".join(action.option_strings) or action.dest
        if not action.help or action.help == argparse.SUPPRESS:
            problems.append(f"{path} {name}: no help text")
        elif action.option_strings and not action.required and not isinstance(action, FLAGS) \
                and "default" not in action.help.lower():
            problems.append(f"{path} {name}: help does not state the default")
    return problems


def test_every_option_has_help_that_states_its_default():
    problems = [problem for path, parser in [("seaslug", build_parser()), *_command_parsers()]
                for problem in _problems(path, parser)]
    assert problems == []


def test_version():
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", "--version"], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0
    assert result.stdout.startswith("seaslug ") and result.stdout.split()[1][0].isdigit()


@pytest.mark.parametrize("argv, message", [
    (["sitl", "--speedup", "0"], "speed-up must be more than 0"),
    (["sitl", "--speedup", "fast"], "not a number: 'fast'"),
    (["sitl", "--instance", "255"], "instance must be 0..254"),
    (["sitl", "--out", "udp:1.2.3.4:5"], "unknown scheme"),
    (["autopilot", "--speedup", "-2"], "speed-up must be more than 0"),
])
def test_bad_sitl_values_are_one_sentence_and_exit_2(argv, message):
    result = subprocess.run([sys.executable, "-m", "seaslug.cli", *argv], capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert message in result.stderr and "Traceback" not in result.stderr
