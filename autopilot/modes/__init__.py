"""The modes as ArduPilot Rover's `mode.h` has them (enter / update / exit, attribute queries): the base
and Manual, Hold and Fault in `behaviours`, Auto, Return and Guided in their own modules."""
