"""The enum numbers spelled out in mavlink_dialect.enums are pymavlink's, from the generated dialect."""
import mavlink_dialect
from mavlink_dialect import enums

mav = mavlink_dialect.mavlink()


def test_enum_numbers_match_the_generated_dialect():
    names = [name for name in dir(enums) if name.startswith("MAV_")]
    assert {name.split("_")[1] for name in names} == {"CMD", "SEVERITY", "PARAM"}
    for name in names:
        assert getattr(enums, name) == getattr(mav, name), name


def test_every_severity_is_named():
    assert sorted(getattr(enums, n) for n in dir(enums) if n.startswith("MAV_SEVERITY_")) == list(range(8))
