"""SocketCAN problems name their fix: the adapter missing, the interface down, no SocketCAN in the kernel."""
from __future__ import annotations

import pytest

import canbus.bus as bus
from canbus.bus import CanBusUnavailable, open_bus


def _fake_interface(tmp_path, name: str, flags: str):
    (tmp_path / name).mkdir()
    (tmp_path / name / "flags").write_text(flags + "\n")


def test_a_missing_adapter_names_ip_link(tmp_path):
    with pytest.raises(CanBusUnavailable, match=r"no SocketCAN interface 'can7'.*`sudo ip link set can7 up type can "
                                                r"bitrate 250000`"):
        bus._check_socketcan_up("can7", 250000, sys_class_net=tmp_path)


def test_a_down_interface_names_the_command_that_brings_it_up(tmp_path):
    _fake_interface(tmp_path, "can0", "0x80")  # IFF_NOARP, not IFF_UP
    with pytest.raises(CanBusUnavailable, match=r"'can0' is down: bring it up with `sudo ip link set can0 up type "
                                                r"can bitrate 125000`"):
        bus._check_socketcan_up("can0", 125000, sys_class_net=tmp_path)


def test_an_up_interface_passes(tmp_path):
    _fake_interface(tmp_path, "can0", "0xc1")
    bus._check_socketcan_up("can0", 250000, sys_class_net=tmp_path)


def test_open_bus_on_this_machine_says_what_to_do():
    # this test machine has no can0 (and its kernel no SocketCAN): either way the message has the fix
    with pytest.raises(CanBusUnavailable, match=r"sudo (ip link set can0 up type can bitrate 250000|modprobe can_raw)"):
        open_bus("socketcan", "can0", bitrate=250000)
