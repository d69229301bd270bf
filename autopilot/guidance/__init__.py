"""Guidance and control (thesis §4.4): L2+ aim point, lateral acceleration, rudder mapping, throttle."""
