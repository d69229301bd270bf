"""State of charge of the actuator bank from what the power node measures (PGN 127508).

The bank is four 6 V lead-acid batteries in series, 220 Ah (thesis §2.3): twelve cells whose rest
voltage runs linearly from 1.98 V (empty) to 2.12 V (full) per cell. Under load the terminal voltage
sags by the current times the bank's internal resistance, so that drop is added back first.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class LeadAcidBank:
    cells: int
    internal_resistance_ohm: float
    empty_cell_v: float = 1.98
    full_cell_v: float = 2.12

    def state_of_charge(self, voltage_v: float, current_a: float) -> float:
        """0..1 from the terminal voltage and the load current (A drawn, negative charging); NaN unknown."""
        if not math.isfinite(voltage_v) or voltage_v <= 0.0:
            return math.nan
        rest_v = voltage_v + (current_a * self.internal_resistance_ohm if math.isfinite(current_a) else 0.0)
        fraction = (rest_v / self.cells - self.empty_cell_v) / (self.full_cell_v - self.empty_cell_v)
        return min(max(fraction, 0.0), 1.0)


ACTUATOR_BANK = LeadAcidBank(cells=12, internal_resistance_ohm=0.012)
