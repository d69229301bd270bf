"""Where a command writes its results, checked before the command does any work.

A file argument (`sweep --out`, `evaluate --json`, `mission preview --png`, `mission pattern -o`)
must name a folder that exists and a format the command writes: a mistyped folder is refused in one
sentence rather than created, so results never land somewhere unexpected. A folder argument
(`evaluate --plots DIR`, `evaluate --log DIR`) names the folder to write into, so it is created when
missing; the folder it sits in must exist, by the same rule.
"""
from __future__ import annotations

from pathlib import Path
from typing import Iterable


class OutputError(ValueError):
    """An output path the command cannot write; the message is one sentence."""


def check_output_file(path: Path, suffixes: Iterable[str] | None = None) -> Path:
    """`path` if the command can write it: its folder exists and, with `suffixes`, its extension is one of them."""
    if suffixes is not None:
        suffixes = tuple(suffixes)
        if path.suffix.lower() not in suffixes:
            kind = f"{path.suffix} files" if path.suffix else "files without an extension"
            raise OutputError(f"cannot write {kind} ({path}); use one of {', '.join(suffixes)}")
    if path.is_dir():
        raise OutputError(f"cannot write {path}: it is a folder; give a file name")
    if not path.parent.is_dir():
        raise OutputError(f"cannot write {path}: the folder {path.parent} does not exist")
    return path


def check_output_folder(path: Path) -> Path:
    """`path` if the command can write into it: it is a folder, or can be made in a folder that exists."""
    if path.exists() and not path.is_dir():
        raise OutputError(f"cannot write into {path}: it is a file, not a folder")
    if not path.parent.is_dir():
        raise OutputError(f"cannot write into {path}: the folder {path.parent} does not exist")
    return path
