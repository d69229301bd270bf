"""MAVProxy (headless) as the ground station of a MavlinkLink vehicle: detection both ways."""
import asyncio
import sys
from pathlib import Path

from gcs_bridge.link import MavlinkLink

from link_helpers import beat_as_boat

MAVPROXY = Path(sys.executable).with_name("mavproxy.py")


async def test_mavproxy_detects_the_vehicle_and_is_latched_as_gcs(tmp_path):
    async with MavlinkLink(["udpin:127.0.0.1:0"]) as link:
        port = link.endpoints[0].local_address[1]

        beating = asyncio.ensure_future(beat_as_boat(link, custom_mode=0))
        proxy = await asyncio.create_subprocess_exec(
            sys.executable, str(MAVPROXY), f"--master=udpout:127.0.0.1:{port}", "--daemon",
            f"--state-basedir={tmp_path}", "--default-modules=", stdout=asyncio.subprocess.PIPE,
            stderr=asyncio.subprocess.STDOUT)
        output = []
        try:
            async def detected():
                while True:
                    line = (await proxy.stdout.readline()).decode(errors="replace")
                    if not line:
                        return False
                    output.append(line)
                    if "Detected vehicle 1:1" in line:
                        return True
            assert await asyncio.wait_for(detected(), 15), "".join(output)
            loop = asyncio.get_running_loop()
            deadline = loop.time() + 5
            while link.gcs.latched(link.clock()) is None and loop.time() < deadline:
                await asyncio.sleep(0.05)
        finally:
            beating.cancel()
            proxy.kill()
            await proxy.wait()
        assert link.gcs.latched(link.clock()).system_id == 255  # MAVProxy's default source system
