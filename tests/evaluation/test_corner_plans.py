"""The corner table the autopilot flies is what `python -m evaluation.corner_plans` generates."""
import math

import pytest

from autopilot.guidance import corner_table
from autopilot.guidance.corner_plan import RUDDER_SLEW_RPS, corner_plan
from evaluation.corner_plans import SPEEDS_MPS, TURNS_DEG, switch_time, table_row
from sim.rudder import SLEW_RATE_RPS
from sim.vessel import WHEELBASE_M


def test_the_autopilot_plans_for_the_rudder_the_plant_models():
    assert RUDDER_SLEW_RPS == SLEW_RATE_RPS


def test_the_table_covers_the_generated_grid():
    assert corner_table.SPEEDS_MPS == SPEEDS_MPS and corner_table.TURNS_DEG == TURNS_DEG
    assert [len(row) for row in corner_table.PLANS] == [len(TURNS_DEG)] * len(SPEEDS_MPS)


@pytest.mark.parametrize("speed_index, turn_deg", [(1, 90), (1, 125), (0, 50)])
def test_rows_regenerate_identically(speed_index, turn_deg):
    row = corner_table.PLANS[speed_index][TURNS_DEG.index(turn_deg)]
    assert table_row(turn_deg, SPEEDS_MPS[speed_index]) == row


def test_the_switch_comes_where_the_plan_reaches_the_switch_point():
    plan = corner_plan(math.radians(90.0), 1.45, WHEELBASE_M)
    assert switch_time(plan, plan.departure_m, 1.45) == 0.0          # switch point at the departure
    assert switch_time(plan, -100.0, 1.45) >= plan.duration_s - 0.01  # never reached: the plan's end
