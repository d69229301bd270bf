"""Benchmark of the CAN codecs: microseconds per encode/decode of typical SeaSlug frames.

    .venv/bin/python -m canbus.bench_codecs [--count 10000]

Prints figures; asserts nothing.
"""
from __future__ import annotations

import argparse
import time
from collections.abc import Callable

from canbus.custom import decode_custom, encode_custom
from canbus.frames import BusDecoder
from canbus.n2k import N2kReceiver, encode_pgn

GNSS = dict(sid=1, date=20435, time=43200.25, latitude=36.96, longitude=-122.0, altitude=3.5, numberOfSvs=9)


def _per_call_us(action: Callable[[], object], count: int) -> float:
    start = time.perf_counter()
    for _ in range(count):
        action()
    return (time.perf_counter() - start) / count * 1e6


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=10000)
    count = parser.parse_args(argv).count
    imu = encode_custom("IMU_DATA", yaw=0.1, pitch=0.0, roll=0.0)
    (fix,) = encode_pgn(129025, dict(latitude=36.96, longitude=-122.0), source=5)
    gnss = encode_pgn(129029, GNSS, source=5)
    receiver, decoder = N2kReceiver(), BusDecoder()

    def feed_gnss() -> None:
        for frame in gnss:
            receiver.feed(frame)

    figures = {
        "encode_custom IMU_DATA": lambda: encode_custom("IMU_DATA", yaw=0.1, pitch=0.0, roll=0.0),
        "decode_custom IMU_DATA": lambda: decode_custom(imu),
        "encode_pgn 129025": lambda: encode_pgn(129025, dict(latitude=36.96, longitude=-122.0), source=5),
        "N2kReceiver.feed 129025": lambda: receiver.feed(fix),
        "encode_pgn 129029 (7 frames)": lambda: encode_pgn(129029, GNSS, source=5),
        "N2kReceiver 129029 (7 frames)": feed_gnss,
        "BusDecoder.decode IMU_DATA": lambda: decoder.decode(imu),
        "BusDecoder.decode 129025": lambda: decoder.decode(fix),
    }
    for label, action in figures.items():
        print(f"{label:32s} {_per_call_us(action, count):8.2f} us")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
