"""A short mission on the SeaSlug from a plain MAVSDK-Python 4 script: connect, wait for a GPS fix,
upload with the mission plugin, arm, start, follow the progress until is_mission_finished().

    make sitl                                            # in one terminal (or the boat, on the radio)
    .venv/bin/python examples/mavsdk_mission.py          # in another; --help for the options

MAVSDK-Python 4 is not the API of the older tutorials (`from mavsdk import System`,
`await drone.connect(...)`, `drone.mission`): there is a `Mavsdk` object per program, connections are
added to it, `first_autopilot()` returns the boat, and each plugin is built on that system
(`MissionAsync(system)`). Failures raise the plugin's error (`MissionError`, `ActionError`) with a
`.result`. The boat presents itself as ArduPilot Rover, so MAVSDK's mission plugin keeps home in
item 0 for it; the mission below is just the waypoints.
"""
from __future__ import annotations

import argparse
import asyncio
import math
import sys

from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
from mavsdk.asyncio.plugins.action import ActionAsync, ActionError
from mavsdk.asyncio.plugins.mission import MissionAsync, MissionError, MissionItem, MissionPlan
from mavsdk.asyncio.plugins.telemetry import TelemetryAsync

EARTH_RADIUS_M = 6378137.0


def offset(lat_deg: float, lon_deg: float, north_m: float, east_m: float) -> tuple[float, float]:
    """The point north_m / east_m from (lat, lon): flat-earth, fine for a few hundred metres."""
    lat = lat_deg + math.degrees(north_m / EARTH_RADIUS_M)
    lon = lon_deg + math.degrees(east_m / (EARTH_RADIUS_M * math.cos(math.radians(lat_deg))))
    return lat, lon


def waypoint(lat: float, lon: float, speed_m_s: float) -> MissionItem:
    return MissionItem(latitude_deg=lat, longitude_deg=lon, relative_altitude_m=0.0, speed_m_s=speed_m_s,
                       is_fly_through=True, camera_action=MissionItem.CameraAction.NONE,
                       vehicle_action=MissionItem.VehicleAction.NONE)


async def run(url: str, leg_m: float, speed_m_s: float, timeout_s: float) -> int:
    config = Configuration.create_with_component_type(ComponentType.GROUND_STATION)
    async with Mavsdk(config) as mavsdk:
        await mavsdk.add_any_connection(url)
        boat = await mavsdk.first_autopilot(timeout_s=30.0)
        if boat is None:
            print(f"no boat answered on {url}", file=sys.stderr)
            return 1
        telemetry, mission = TelemetryAsync(boat), MissionAsync(boat)

        print("waiting for a GPS fix ...")
        async for position in telemetry.subscribe_position():
            if math.isfinite(position.latitude_deg):
                break
        lat, lon = position.latitude_deg, position.longitude_deg
        corners = [(leg_m, 0.0), (leg_m, leg_m)]       # ahead (north), then to the right (east)
        plan = MissionPlan([waypoint(*offset(lat, lon, north, east), speed_m_s) for north, east in corners])
        await mission.upload_mission(plan)
        print(f"uploaded {len(corners)} waypoints")

        try:
            await ActionAsync(boat).arm()
            await mission.start_mission()
        except (ActionError, MissionError) as exc:
            print(f"the boat refused: {exc.result.name}", file=sys.stderr)
            return 1
        print("mission started")

        async def progress() -> None:
            async for step in mission.subscribe_mission_progress():
                print(f"mission progress {step.current}/{step.total}")

        reporter = asyncio.ensure_future(progress())
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout_s
        try:
            while not await mission.is_mission_finished():
                if loop.time() > deadline:
                    print(f"the mission did not finish within {timeout_s:g} s", file=sys.stderr)
                    return 1
                await asyncio.sleep(1.0)
        finally:
            reporter.cancel()
            await asyncio.gather(reporter, return_exceptions=True)
        print("mission finished")
        return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", default="udpin://0.0.0.0:14540", help="MAVSDK connection URL (SITL sends to 14540)")
    parser.add_argument("--leg", type=float, default=40.0, help="metres of each of the two legs (default 40)")
    parser.add_argument("--speed", type=float, default=1.5, help="ground speed in m/s (default 1.5)")
    parser.add_argument("--timeout", type=float, default=300.0, help="give up after this many seconds (default 300)")
    args = parser.parse_args()
    return asyncio.run(run(args.url, args.leg, args.speed, args.timeout))


if __name__ == "__main__":
    sys.exit(main())
