"""The SeaSlug MAVLink dialect: `seaslug.xml` is the single source; the pymavlink module is generated.

    import mavlink_dialect
    mav = mavlink_dialect.mavlink()                 # generated module: MAVLink class, enums, messages
    mavutil = mavlink_dialect.mavutil()             # pymavlink mavutil, MAVLink 2, dialect registered
    conn = mavutil.mavlink_connection("udpout:127.0.0.1:14550", dialect=mavlink_dialect.DIALECT_NAME)
    xml = mavlink_dialect.xml_path()                # for MAVSDK MavlinkDirect.load_custom_xml()

Importing this package sets MAVLINK20=1, which mavutil reads when it is imported and whenever it
picks a dialect; without it pymavlink silently falls back to MAVLink 1 modules.

Where the generated module comes from, first hit wins:
1. `mavlink_dialect/_generated/` written by the setuptools build hook (wheels), if its recorded
   digest matches the shipped XML;
2. a per-user cache directory keyed by the XML digest (editable installs, source checkouts),
   generated on first use (about 0.5 s). `SEASLUG_MAVLINK_CACHE` overrides the cache location.
"""
from __future__ import annotations

import functools
import importlib
import os
import tempfile
from pathlib import Path
from types import ModuleType

os.environ["MAVLINK20"] = "1"

DIALECT_NAME = "seaslug"
PACKAGED_DIR_NAME = "_generated"  # where setup.py's build hook puts the module inside a wheel

_PACKAGE_DIR = Path(__file__).resolve().parent


def xml_path() -> Path:
    """Path of the dialect XML (it includes common.xml by bare name, as MAVSDK and mavgen expect)."""
    return _PACKAGE_DIR / f"{DIALECT_NAME}.xml"


def _cache_root() -> Path:
    override = os.environ.get("SEASLUG_MAVLINK_CACHE")
    if override:
        return Path(override)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "seaslug" / "mavlink"


@functools.lru_cache(maxsize=1)
def generated_module_dir() -> Path:
    """Directory holding the generated `seaslug.py` for the current XML, generating it if needed."""
    from .generation import is_current, write_module, xml_digest

    digest = xml_digest(xml_path())
    packaged = _PACKAGE_DIR / PACKAGED_DIR_NAME
    if is_current(packaged, DIALECT_NAME, digest):
        return packaged
    for root in (_cache_root(), Path(tempfile.gettempdir()) / f"seaslug-mavlink-{os.getuid()}"):
        cached = root / digest[:16]
        if is_current(cached, DIALECT_NAME, digest):
            return cached
        try:
            write_module(xml_path(), cached, DIALECT_NAME)
        except OSError:
            continue  # read-only home (CI sandbox): try the next location
        return cached
    raise OSError("no writable cache directory for the generated SeaSlug MAVLink module")


def _register() -> None:
    """Make the module importable as pymavlink.dialects.v20.seaslug, the only form mavutil accepts."""
    import pymavlink.dialects.v20 as v20

    module_dir = str(generated_module_dir())
    if module_dir not in v20.__path__:
        v20.__path__.append(module_dir)


def mavlink() -> ModuleType:
    """The generated pymavlink dialect module (`MAVLink`, `MAVLink_*_message`, enums, constants)."""
    _register()
    return importlib.import_module(f"pymavlink.dialects.v20.{DIALECT_NAME}")


def mavutil() -> ModuleType:
    """pymavlink's mavutil speaking MAVLink 2 with the SeaSlug dialect as its default dialect."""
    _register()
    from pymavlink import mavutil as _mavutil

    if _mavutil.current_dialect != DIALECT_NAME or _mavutil.mavlink.WIRE_PROTOCOL_VERSION != "2.0":
        _mavutil.set_dialect(DIALECT_NAME)
    return _mavutil
