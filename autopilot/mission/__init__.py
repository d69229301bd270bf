"""Missions (thesis §2.6): the validated mission store and the sequencer that turns it into legs."""
