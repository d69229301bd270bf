"""Regenerate the docs that are derived from code: `python docs/generate.py`.

tests/docs checks that the committed files equal what this writes, so they cannot drift.
"""
from __future__ import annotations

from pathlib import Path

from autopilot.params import ParameterStore

DOCS = Path(__file__).resolve().parent

PARAMETERS_HEADER = """# Autopilot parameters

The single parameter table of the autopilot (`autopilot/params.py`). The MAVLink parameter service
(QGroundControl's parameter editor, MAVSDK, MAVProxy `param`), the saved parameter file and this page all
come from it. Every value travels as REAL32; integer parameters must be set to whole numbers.
Parameters marked "locked in Auto" are refused while the boat is in Auto (a STATUSTEXT says why).

"""


def generated_files() -> dict[Path, str]:
    return {DOCS / "parameters.md": PARAMETERS_HEADER + ParameterStore().generate_markdown()}


if __name__ == "__main__":
    for path, text in generated_files().items():
        path.write_text(text)
        print(f"wrote {path}")
