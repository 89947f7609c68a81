"""Command-line input and output checks shared by the ``glshade`` commands.

Every output is checked before any work starts: a known extension, an existing folder, and
never one of the command's inputs (the scene file, its mesh files, the images compared).
Files themselves are written atomically by :func:`glshade.frame.atomic_write`.
"""
from __future__ import annotations

import os
from pathlib import Path

from glshade.model.errors import GlshadeError


class UsageError(GlshadeError):
    """A bad command-line value; the message names the option."""


def parse_size(text: str) -> tuple[int, int]:
    """``"640x480"`` -> (640, 480); a single number means a square."""
    parts = text.lower().split("x")
    try:
        w, h = (int(parts[0]), int(parts[-1])) if len(parts) in (1, 2) else (0, 0)
    except ValueError:
        w = h = 0
    if w < 1 or h < 1:
        raise UsageError(f"--size: expected WIDTHxHEIGHT in pixels (e.g. 640x480), got {text!r}")
    return w, h


def size_type(text: str) -> tuple[int, int]:
    """:func:`parse_size` as an argparse ``type=`` (the message without the option name)."""
    import argparse

    try:
        return parse_size(text)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--size: ")) from None


def check_output(path, inputs, suffixes: tuple[str, ...], option: str) -> Path:
    """``path`` as a Path if it may be written: suffix in ``suffixes``, its folder exists (it is
    created if missing), and it is none of ``inputs`` (compared resolved, and by inode where both
    exist)."""
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise UsageError(f"{option}: {path}: unsupported extension {path.suffix or '(none)'!r};"
                         f" use {' or '.join(suffixes)}")
    if not path.parent.is_dir():
        try:                       # every command creates its output folders
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"{option}: {path}: cannot create folder {path.parent} "
                             f"({exc.strerror or exc})") from None
    if path.is_dir():
        raise UsageError(f"{option}: {path}: is a folder")
    for source in inputs:
        source = Path(source)
        same = path.resolve() == source.resolve()
        if not same and path.exists() and source.exists():
            same = os.path.samefile(path, source)
        if same:
            raise UsageError(f"{option}: {path}: is an input of this command; "
                             "glshade never overwrites its inputs, choose another name")
    return path


def check_folder(path, option: str) -> Path:
    """``path`` as a Path if files may be written into it: a folder, created if missing (not
    an existing file)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option}: {path}: is a file, not a folder; name a folder (it is "
                         "created if missing)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{option}: {path}: cannot create the folder "
                         f"({exc.strerror or exc})") from None
    return path


def distinct(paths: list[Path], option: str) -> list[Path]:
    """``paths`` unless two name the same file."""
    seen = set()
    for p in paths:
        key = p.resolve()
        if key in seen:
            raise UsageError(f"{option}: {p}: given twice")
        seen.add(key)
    return paths


def add_compression_option(parser) -> None:
    """``--compression fast|small|0-9`` (``args.compression``): how hard PNG outputs are
    deflated; the pixels are the same whichever (:mod:`glshade.png`, docs/png.md)."""
    import argparse

    from glshade.png import DEFAULT_COMPRESSION, check_compression

    def parse(text: str):
        try:
            return check_compression(text, "--compression")
        except GlshadeError as exc:
            raise argparse.ArgumentTypeError(str(exc).removeprefix("--compression: ")) from None

    parser.add_argument("--compression", type=parse, default=DEFAULT_COMPRESSION,
                        metavar="fast|small|0-9",
                        help="PNG compression: fast (default: ISA-L, what datasets want), small "
                             "(libdeflate 9: about 0.55x the size, slower) or a deflate level; "
                             "the pixels are identical")
