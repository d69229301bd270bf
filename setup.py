"""Build hook: generate the SeaSlug pymavlink dialect module into wheels (metadata is in pyproject.toml).

Editable installs skip it; `mavlink_dialect` then generates into a cache directory on first import.
"""
import importlib.util
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent


def _load_generation():
    # Load the generator by path: importing the package would run its import-time registration.
    spec = importlib.util.spec_from_file_location("_seaslug_generation", ROOT / "mavlink_dialect" / "generation.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class BuildPyWithMavlinkDialect(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        generation = _load_generation()
        generation.write_module(ROOT / "mavlink_dialect" / "seaslug.xml",
                                Path(self.build_lib) / "mavlink_dialect" / "_generated", "seaslug")


setup(cmdclass={"build_py": BuildPyWithMavlinkDialect})
