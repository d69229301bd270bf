"""Reading MAVSDK telemetry streams in tests."""
from __future__ import annotations

import asyncio


async def first(stream, accept=lambda value: True, timeout: float = 20.0):
    """The first value of a MAVSDK subscription that `accept`s; TimeoutError after `timeout` s."""
    async def take():
        async for value in stream:
            if accept(value):
                return value
    return await asyncio.wait_for(take(), timeout)
