"""Modes as classes with enter/exit/update (after ArduPilot Rover `mode.h`), see `modes.behaviours`."""
