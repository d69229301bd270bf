"""Reliability tooling: fuzz strategies, the fault campaign table, the soak and the long fuzz run."""
