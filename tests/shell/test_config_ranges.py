"""Every configuration value with a known range is checked when the config is read: one sentence, no crash later."""
from __future__ import annotations

import pytest

from seaslug.config import ConfigError, load_config


def test_the_packaged_defaults_pass():
    load_config()


@pytest.mark.parametrize("overrides, words", [
    ({"vehicle": {"system_id": 300}}, "system ids are 1..255"),
    ({"vehicle": {"system_id": 0}}, "system ids are 1..255"),
    ({"vehicle": {"component_id": 256}}, "component ids are 1..255"),
    ({"can": {"bitrate": 5_000_000}}, "1 Mbit/s"),
    ({"mavlink": {"endpoints": ["udpout:127.0.0.1:0"]}}, "out of range 1..65535"),
    ({"mavlink": {"endpoints": ["udpin:127.0.0.1:70000"]}}, "out of range 0..65535"),
    ({"mavlink": {"endpoints": ["serial:/dev/ttyUSB0:12345"]}}, "not a standard serial baud rate"),
    ({"mavlink": {"endpoints": ["tcp:127.0.0.1:5760"]}}, "unknown scheme"),
    ({"mavlink": {"endpoints": [5]}}, "must be strings"),
    ({"mavlink": {"profile": "px4"}}, "profile = 'px4' is unknown"),
    ({"mavlink": {"telemetry": "fast"}}, "telemetry = 'fast' is unknown"),
    ({"mavlink": {"signing_key": "00ff"}}, "32 bytes"),
    ({"log": {"max_file_mb": 0}}, "1 MiB to 1 TiB"),
    ({"log": {"max_file_mb": 10**9}}, "1 MiB to 1 TiB"),
    ({"sitl": {"can_hub_port": 70000}}, "TCP ports are 1..65535"),
])
def test_a_value_out_of_its_range_is_refused_in_one_sentence(overrides, words):
    with pytest.raises(ConfigError) as refused:
        load_config(overrides=overrides)
    text = str(refused.value)
    assert words in text and "\n" not in text


def test_a_file_value_out_of_range_names_section_and_key(tmp_path):
    path = tmp_path / "boat.toml"
    path.write_text("[vehicle]\nsystem_id = 300\n")
    with pytest.raises(ConfigError, match=r"\[vehicle\] system_id = 300 is out of range"):
        load_config(path)
