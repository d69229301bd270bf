"""Two pseudo-terminals joined back to back, like a pair of telemetry radios (what socat would do).

Each side gets a device path (the pty slave) that pyserial and MAVSDK open as a serial port; a thread
copies bytes between the two masters. The baud rate is not emulated.
"""
from __future__ import annotations

import os
import select
import threading
import tty


class PtyBridge:
    def __init__(self) -> None:
        self._masters: list[int] = []
        self._slaves: list[int] = []  # kept open so a master never reads EIO while no one has the port open
        self.paths: list[str] = []
        for _ in range(2):
            master, slave = os.openpty()
            tty.setraw(slave)
            self._masters.append(master)
            self._slaves.append(slave)
            self.paths.append(os.ttyname(slave))
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._pump, name="pty-bridge", daemon=True)

    def _pump(self) -> None:
        a, b = self._masters
        peer = {a: b, b: a}
        while not self._stop.is_set():
            ready, _, _ = select.select([a, b], [], [], 0.1)
            for fd in ready:
                try:
                    data = os.read(fd, 4096)
                except OSError:  # the slave side is not open yet, or was closed
                    continue
                if data:
                    os.write(peer[fd], data)

    def __enter__(self) -> "PtyBridge":
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        for fd in self._masters + self._slaves:
            os.close(fd)
