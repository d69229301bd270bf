"""Sensing (thesis §4.2-4.3 inputs): decoded CAN frames into a timestamped sensor state and node health."""
