"""Fixtures of the link tests."""
import pytest

import mavlink_dialect
from link_helpers import MAVUTIL


@pytest.fixture
def pymavlink_peers():
    """Factory for pymavlink connections that are closed after the test."""
    opened = []

    def connect(url, **kwargs):
        conn = MAVUTIL.mavlink_connection(url, dialect=mavlink_dialect.DIALECT_NAME, **kwargs)
        opened.append(conn)
        return conn

    yield connect
    for conn in opened:
        conn.close()
