"""Run-time control of a plant: one command (a dict, JSON on the wire) in, one reply dict out.

The same commands come from Python (`apply_command(plant, {...})`), from the control channel of the
`seaslug sim` process (one JSON object per line on 127.0.0.1) and from its command line
(`seaslug sim --send "inject gps_outage"`, parsed by `parse_command_text`). Refusals are replies
with ok=false and a reason, never exceptions.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from sim.environment import SEA_STATES
from sim.faults import Fault
from sim.plant import Plant

COMMANDS = ("inject", "clear", "transmitter", "current", "sea_state", "truth", "faults")
TEXT_HELP = (
    "inject FAULT [name=value ...] | clear FAULT | tx [on|off] [manual|auto] [calibrate] [rudder=X] "
    "[throttle=Y] | current NORTH_MPS EAST_MPS | sea-state NAME | truth | faults"
)


class CommandError(ValueError):
    """A command that cannot be understood; the message says why."""


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CommandError(f"{what} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise CommandError(f"{what} must be finite, got {text!r}")
    return value


def _assignments(words: list[str]) -> dict[str, float]:
    values = {}
    for word in words:
        name, sep, value = word.partition("=")
        if not sep or not name:
            raise CommandError(f"expected name=value, got {word!r}")
        values[name] = _number(value, name)
    return values


def parse_command_text(text: str) -> dict[str, Any]:
    """The command-line form (see TEXT_HELP) -> the command dict."""
    words = text.split()
    if not words:
        raise CommandError(f"empty command; use: {TEXT_HELP}")
    verb, rest = words[0].lower(), words[1:]
    if verb in ("inject", "clear"):
        if not rest:
            raise CommandError(f"{verb} needs a fault name: {', '.join(f.value for f in Fault)}")
        command: dict[str, Any] = {"cmd": verb, "fault": rest[0]}
        if verb == "inject":
            command["params"] = _assignments(rest[1:])
        elif rest[1:]:
            raise CommandError("clear takes only the fault name")
        return command
    if verb in ("tx", "transmitter"):
        command = {"cmd": "transmitter"}
        for word in rest:
            if word in ("on", "off"):
                command["on"] = word == "on"
            elif word in ("manual", "auto"):
                command["manual"] = word == "manual"
            elif word == "calibrate":
                command["calibrate"] = True
            else:
                for name, value in _assignments([word]).items():
                    if name not in ("rudder", "throttle"):
                        raise CommandError(f"transmitter has no {name!r}; use rudder= or throttle=")
                    command[name] = value
        return command
    if verb == "current":
        if len(rest) != 2:
            raise CommandError("current needs NORTH_MPS EAST_MPS")
        return {"cmd": "current", "north_mps": _number(rest[0], "north"), "east_mps": _number(rest[1], "east")}
    if verb in ("sea-state", "sea_state"):
        if len(rest) != 1:
            raise CommandError(f"sea-state needs one of {', '.join(SEA_STATES)}")
        return {"cmd": "sea_state", "name": rest[0]}
    if verb in ("truth", "faults") and not rest:
        return {"cmd": verb}
    raise CommandError(f"unknown command {text!r}; use: {TEXT_HELP}")


def apply_command(plant: Plant, command: Any) -> dict[str, Any]:
    """Carry out one command on `plant`; the reply says ok or why not."""
    if not isinstance(command, dict) or not isinstance(command.get("cmd"), str):
        return {"ok": False, "error": f"a command is an object with a 'cmd' string, one of {', '.join(COMMANDS)}"}
    name = command["cmd"]
    try:
        if name == "inject":
            params = command.get("params") or {}
            if not isinstance(params, dict):
                raise CommandError("params must be an object of name: number")
            plant.inject(str(command.get("fault")), **params)
        elif name == "clear":
            plant.clear(str(command.get("fault")))
        elif name == "transmitter":
            tx = plant.transmitter
            tx.set(on=command.get("on"), manual=command.get("manual"), rudder=command.get("rudder"),
                   throttle=command.get("throttle"))
            if command.get("calibrate"):
                tx.calibrate_rudder()
            return {"ok": True, "transmitter": {"on": tx.on, "manual": tx.manual, "rudder": tx.rudder,
                                                "throttle": tx.throttle}}
        elif name == "current":
            plant.set_current(float(command["north_mps"]), float(command["east_mps"]))
        elif name == "sea_state":
            plant.set_sea_state(str(command.get("name")))
        elif name == "truth":
            return {"ok": True, "truth": dataclasses.asdict(plant.truth)}
        elif name != "faults":
            return {"ok": False, "error": f"unknown command {name!r}; one of {', '.join(COMMANDS)}"}
    except (ValueError, TypeError, KeyError) as exc:
        return {"ok": False, "error": f"{name}: {exc}"}
    return {"ok": True, "faults": {fault.value: params for fault, params in plant.faults.items()}}
