"""SeaSlug custom 11-bit CAN frames, encoded and decoded through cantools and `seaslug.dbc`.

Signals are in SI where the frame has a physical scale (rad, rad/s, m/s^2, m/s, V). A signal whose DBC
value table names a raw value NOT_AVAILABLE (the node's "invalid" sentinel) decodes to None, and None
encodes to that sentinel, so an invalid reading can never be mistaken for a measurement.
"""
from __future__ import annotations

import math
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


def message_names() -> list[str]:
    return [message.name for message in database().messages]


class CustomEncoder:
    """The one encoder of a DBC message, signal values in SI; the message and its signals are looked up once.

    Strict (the default): every signal required, None sends the signal's "not available" value, and a
    value outside the DBC range, NaN, or one that would read as "not available" is refused with
    CanEncodeError. `saturate=True` is for emulated sensors: a value beyond what the field can carry
    pegs at the field's limit, as a real sensor's reading does; it does not wrap.
    """

    def __init__(self, name: str) -> None:
        try:
            self._message = database().get_message_by_name(name)
        except KeyError:
            raise CanEncodeError(f"unknown custom frame {name!r}") from None
        self.name = name
        self.frame_id = self._message.frame_id
        self.length = self._message.length
        self._names = frozenset(self._message.signal_tree)
        self._sentinels = _sentinels(name)
        self._fields = [(s.name, s.conversion, *_field_limits(s)) for s in self._message.signals]

    def payload(self, signals: dict[str, float | int | None], saturate: bool = False) -> bytes:
        if signals.keys() != self._names:
            missing, unknown = sorted(self._names - set(signals)), sorted(set(signals) - self._names)
            raise CanEncodeError(f"{self.name}: missing signals {missing}, unknown signals {unknown}")
        raw: dict[str, int | float] = {}
        for signal_name, conversion, low, high in self._fields:
            value = signals[signal_name]
            if value is None:
                if signal_name not in self._sentinels:
                    raise CanEncodeError(f"{self.name}.{signal_name} has no 'not available' value; None cannot be sent")
                raw[signal_name] = self._sentinels[signal_name]
                continue
            if math.isnan(value):
                raise CanEncodeError(f"{self.name}.{signal_name} is NaN")
            counts = conversion.numeric_scaled_to_raw(value)
            if saturate:
                counts = low if counts < low else high if counts > high else counts
            elif self._sentinels.get(signal_name) == counts:
                raise CanEncodeError(f"{self.name}.{signal_name} = {value} would be read as 'not available'; send None")
            raw[signal_name] = counts
        try:
            return self._message.encode(raw, scaling=False, padding=False, strict=not saturate)
        except (cantools.database.EncodeError, ValueError, OverflowError) as exc:
            raise CanEncodeError(f"{self.name}: {exc}") from exc

    def frame(self, signals: dict[str, float | int | None], saturate: bool = False, timestamp: float = 0.0) -> can.Message:
        return can.Message(timestamp=timestamp, arbitration_id=self.frame_id, is_extended_id=False,
                           data=self.payload(signals, saturate), dlc=self.length)


def _field_limits(signal) -> tuple[float, float]:
    """The raw values a signal's bits can carry (any float for an IEEE float signal)."""
    if signal.conversion.is_float:
        return -math.inf, math.inf
    if signal.is_signed:
        return -(1 << (signal.length - 1)), (1 << (signal.length - 1)) - 1
    return 0, (1 << signal.length) - 1


@cache
def custom_encoder(name: str) -> CustomEncoder:
    """The shared `CustomEncoder` of the frame `name` (CanEncodeError for an unknown name)."""
    return CustomEncoder(name)


def encode_custom(name: str, **signals: float | int | None) -> can.Message:
    """Build the standard-id frame `name` from SI signal values (every signal of the frame is required)."""
    return custom_encoder(name).frame(signals)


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
