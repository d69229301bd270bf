"""Generate the pymavlink Python module of a MAVLink dialect XML with pymavlink's own mavgen.

Used by the setuptools build hook (`setup.py`) and by the import-time fallback in
`mavlink_dialect.__init__`. The generated module is never committed or hand-edited.
"""
from __future__ import annotations

import contextlib
import hashlib
import io
import os
import shutil
import tempfile
from pathlib import Path

import pymavlink.dialects.v20 as _v20_dialects
from pymavlink.generator import mavgen, mavparse

# The upstream XMLs ship beside pymavlink's generated modules, not in message_definitions/.
UPSTREAM_XML_DIR = Path(_v20_dialects.__file__).parent


class DialectGenerationError(RuntimeError):
    """mavgen refused the XML (invalid schema, duplicate message id or name, missing include)."""


def xml_digest(xml_file: Path) -> str:
    """SHA-256 of the XML text together with the pymavlink version, so a new generator regenerates."""
    from importlib.metadata import version

    digest = hashlib.sha256(Path(xml_file).read_bytes())
    digest.update(version("pymavlink").encode())
    return digest.hexdigest()


def is_current(module_dir: Path, module_name: str, digest: str) -> bool:
    """True when `module_dir` holds `module_name`.py generated from the XML with this digest."""
    stamp = Path(module_dir) / f"{module_name}.sha256"
    return (Path(module_dir) / f"{module_name}.py").is_file() and stamp.is_file() \
        and stamp.read_text().strip() == digest


def write_module(xml_file: Path, module_dir: Path, module_name: str) -> str:
    """Generate `module_dir/module_name.py` from `xml_file` plus a digest stamp; return the digest."""
    digest = xml_digest(xml_file)
    generate_python([Path(xml_file)], Path(module_dir) / f"{module_name}.py")
    stamp = Path(module_dir) / f"{module_name}.sha256"
    partial = stamp.with_name(f".{stamp.name}.{os.getpid()}.tmp")
    partial.write_text(digest + "\n")
    os.replace(partial, stamp)
    return digest


def generate_python(xml_files: list[Path], output_py: Path, *, validate: bool = True) -> None:
    """Generate one Python module from `xml_files` (each may include upstream XMLs by bare name).

    mavgen resolves `<include>` relative to the including file, so the inputs are copied next to
    every upstream XML in a scratch directory. The module is written to a temporary name and
    renamed into place, so concurrent processes never import a half-written file.
    """
    output_py = Path(output_py)
    output_py.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="mavgen-") as scratch:
        scratch_dir = Path(scratch)
        for upstream in UPSTREAM_XML_DIR.glob("*.xml"):
            shutil.copy(upstream, scratch_dir / upstream.name)
        inputs = []
        for xml_file in xml_files:
            target = scratch_dir / Path(xml_file).name
            shutil.copy(xml_file, target)
            inputs.append(str(target))
        staged = scratch_dir / output_py.name
        opts = mavgen.Opts(str(staged), wire_protocol=mavparse.PROTOCOL_2_0, language="Python3",
                           validate=validate)
        chatter = io.StringIO()
        try:
            with contextlib.redirect_stdout(chatter), contextlib.redirect_stderr(chatter):
                ok = mavgen.mavgen(opts, inputs)
        except SystemExit as exc:  # mavgen calls exit() on some schema errors
            raise DialectGenerationError(f"mavgen exited ({exc.code}):\n{chatter.getvalue()}") from exc
        if ok is False or not staged.exists():
            raise DialectGenerationError(f"mavgen failed for {xml_files}:\n{chatter.getvalue()}")
        partial = output_py.with_name(f".{output_py.name}.{os.getpid()}.tmp")
        shutil.copy(staged, partial)
        os.replace(partial, output_py)
