"""The build hook puts the generated module into the build tree; importing mavlink_dialect means MAVLink 2."""
import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import mavlink_dialect
from mavlink_dialect.generation import xml_digest

REPO = Path(__file__).resolve().parents[2]


def test_build_py_hook_generates_the_module_with_its_digest(tmp_path):
    # Build from a copy so the shared checkout (and its egg-info) stays untouched.
    source = tmp_path / "src"
    source.mkdir()
    for name in ("setup.py", "pyproject.toml", "README.md"):
        shutil.copy(REPO / name, source / name)
    shutil.copytree(REPO / "mavlink_dialect", source / "mavlink_dialect",
                    ignore=shutil.ignore_patterns("__pycache__", "_generated"))
    build_lib = tmp_path / "build_lib"
    subprocess.run([sys.executable, "setup.py", "-q", "build_py", "-d", str(build_lib)], cwd=source,
                   check=True, capture_output=True, timeout=120)

    generated = build_lib / "mavlink_dialect" / "_generated"
    assert (generated / "seaslug.sha256").read_text().strip() == xml_digest(mavlink_dialect.xml_path())
    spec = importlib.util.spec_from_file_location("built_seaslug", generated / "seaslug.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.MAVLINK_MSG_ID_CONTROLLER_DATA == 42180
    assert module.WIRE_PROTOCOL_VERSION == "2.0"


def test_importing_the_package_makes_mavutil_speak_mavlink2():
    code = ("import mavlink_dialect\n"
            "from pymavlink import mavutil\n"
            "print(mavutil.mavlink.WIRE_PROTOCOL_VERSION, mavlink_dialect.mavutil().mavlink.__name__)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60,
                            env={"PATH": "/usr/bin:/bin", "HOME": str(Path.home())})
    assert result.stdout.split() == ["2.0", "pymavlink.dialects.v20.seaslug"]


def test_unwritable_cache_falls_back_to_the_temp_dir(tmp_path):
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("")
    temp = tmp_path / "tmp"
    temp.mkdir()
    code = "import mavlink_dialect; print(mavlink_dialect.generated_module_dir()); mavlink_dialect.mavlink()"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60,
                            env={"PATH": "/usr/bin:/bin", "HOME": str(Path.home()), "TMPDIR": str(temp),
                                 "SEASLUG_MAVLINK_CACHE": str(blocker / "cache")})
    module_dir = Path(result.stdout.strip())
    assert module_dir.parent.parent == temp
    assert (module_dir / "seaslug.py").is_file()
