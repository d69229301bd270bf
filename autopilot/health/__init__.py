"""Health (thesis §2.7): the fault triggers that put the boat in Fault."""
