"""The shell side of the autopilot: what needs the wall clock, files or sockets, around the functional core.

- `service`: the real-time asyncio service (100 Hz loop, CAN bus, MAVLink endpoints)
- `lockstep`: the second shell, plant and core stepped alternately in simulated time
- `cli`, `check`: `seaslug autopilot` and its `--check` dry run
- `recording`, `datalogger`, `log_retention`: the tlog
- `persistence`: parameters and mission kept across restarts
- `loop_timing`: the loop's lateness and compute figures
"""
