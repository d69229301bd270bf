"""SeaSlug custom 11-bit CAN frames, encoded and decoded through cantools and `seaslug.dbc`.

Signals are in SI where the frame has a physical scale (rad, rad/s, m/s^2, m/s, V). A signal whose DBC
value table names a raw value NOT_AVAILABLE (the node's "invalid" sentinel) decodes to None, and None
encodes to that sentinel, so an invalid reading can never be mistaken for a measurement.
"""
from __future__ import annotations

from functools import cache
from importlib import resources

import can
import cantools

NOT_AVAILABLE = "NOT_AVAILABLE"


class CanDecodeError(ValueError):
    """A frame that is not a well-formed SeaSlug custom frame; `reason` is a short machine-readable tag."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason


class CanEncodeError(ValueError):
    """Signals that cannot be encoded into the named frame (unknown name, missing or out-of-range value)."""


@cache
def database() -> cantools.database.can.Database:
    """The parsed `seaslug.dbc` (loaded once)."""
    text = resources.files("canbus").joinpath("seaslug.dbc").read_text()
    return cantools.database.load_string(text, database_format="dbc")


@cache
def _sentinels(name: str) -> dict[str, int]:
    """Signal name -> raw value meaning "not available", for one message."""
    message = database().get_message_by_name(name)
    return {
        signal.name: int(raw)
        for signal in message.signals
        if signal.choices
        for raw, label in signal.choices.items()
        if str(label) == NOT_AVAILABLE
    }


def _raw(message, signal_name: str, value: float | int) -> int | float:
    return message.get_signal_by_name(signal_name).conversion.scaled_to_raw(value)


def message_names() -> list[str]:
    return [message.name for message in database().messages]


def encode_custom(name: str, **signals: float | int | None) -> can.Message:
    """Build the standard-id frame `name` from SI signal values (every signal of the frame is required)."""
    try:
        message = database().get_message_by_name(name)
    except KeyError:
        raise CanEncodeError(f"unknown custom frame {name!r}") from None
    missing = sorted(set(message.signal_tree) - set(signals))
    unknown = sorted(set(signals) - set(message.signal_tree))
    if missing or unknown:
        raise CanEncodeError(f"{name}: missing signals {missing}, unknown signals {unknown}")
    sentinels = _sentinels(name)
    values: dict[str, float | int] = {}
    for signal_name, value in signals.items():
        if value is None:
            if signal_name not in sentinels:
                raise CanEncodeError(f"{name}.{signal_name} has no 'not available' value; None cannot be sent")
            # The sentinel is a raw value; hand cantools its physical equivalent.
            conversion = message.get_signal_by_name(signal_name).conversion
            values[signal_name] = conversion.raw_to_scaled(sentinels[signal_name], decode_choices=False)
        elif value != value:  # NaN
            raise CanEncodeError(f"{name}.{signal_name} is NaN")
        elif signal_name in sentinels and _raw(message, signal_name, value) == sentinels[signal_name]:
            raise CanEncodeError(f"{name}.{signal_name} = {value} would be read as 'not available'; send None")
        else:
            values[signal_name] = value
    try:
        data = message.encode(values, scaling=True, padding=False, strict=True)
    except (cantools.database.EncodeError, ValueError, OverflowError) as exc:
        raise CanEncodeError(f"{name}: {exc}") from exc
    return can.Message(arbitration_id=message.frame_id, is_extended_id=False, data=data, dlc=message.length)


@cache
def _frame(frame_id: int):
    """The DBC message with this id, its name and length (cantools properties, read once) and its "not
    available" raw values (KeyError for an unknown id)."""
    message = database().get_message_by_frame_id(frame_id)
    return message, message.name, message.length, _sentinels(message.name)


def decode_custom(msg: can.Message) -> tuple[str, dict[str, float | int | None]]:
    """Decode a standard-id data frame into (message name, SI signal values); CanDecodeError otherwise."""
    if msg.is_error_frame:
        raise CanDecodeError("error_frame", "CAN error frame")
    if msg.is_remote_frame:
        raise CanDecodeError("remote_frame", f"remote frame 0x{msg.arbitration_id:03X}")
    if msg.is_extended_id:
        raise CanDecodeError("extended_id", f"0x{msg.arbitration_id:08X} is a 29-bit id")
    try:
        message, name, length, sentinels = _frame(msg.arbitration_id)
    except KeyError:
        raise CanDecodeError("unknown_id", f"no custom frame 0x{msg.arbitration_id:03X}") from None
    data = bytes(msg.data)
    if len(data) != length:
        raise CanDecodeError("wrong_dlc", f"{name} needs {length} bytes, got {len(data)}")
    # decode_simple: what decode does for a frame that is not a container (the DBC has none)
    values = message.decode_simple(data, decode_choices=False, scaling=True)
    if sentinels:
        raw = message.decode_simple(data, decode_choices=False, scaling=False)
        for signal_name, sentinel in sentinels.items():
            if raw[signal_name] == sentinel:
                values[signal_name] = None
    return name, values
