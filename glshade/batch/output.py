"""A batch job's output file: encoded in memory, hashed from those bytes, written atomically.

The bytes are the ones :meth:`glshade.Frame.save` writes for the same options (the same PNG
encoder and colour chunks, :mod:`glshade.png`; ``.npy`` through ``numpy.save``), but the
worker keeps them: their SHA-256 for the sidecar comes from memory, not from reading the file
back.  Files are not fsynced one by one: the resume check (:func:`glshade.batch.store.verify`)
compares the size and SHA-256 the sidecar recorded and decodes the image, so a file that a
power cut truncated or left unwritten is rendered again whatever the order the disk kept.  The
batch makes its outputs durable once, at the end (:func:`sync`).  docs/png.md has the
measurements behind this.
"""
from __future__ import annotations

import hashlib
import io
import os
from pathlib import Path

import numpy as np

from glshade.frame import atomic_write, colour_chunks, quantize
from glshade.png import coverage_chunk, encode_png


def encode(frame, job, compression) -> bytes:
    """The file ``job.output`` gets: PNG of ``job.bits`` levels (sRGB-encoded when
    ``job.srgb``) with its colour chunks and its coverage (glCV, as ``Frame.save`` writes
    it: ``glshade diff`` of two outputs counts the pixels both cover), or ``.npy`` float32
    linear colour."""
    if Path(job.output).suffix.lower() == ".npy":
        buf = io.BytesIO()
        np.save(buf, frame.color.astype(np.float32))
        return buf.getvalue()
    if job.bits == 8:
        pixels = frame.to_uint8(bool(job.srgb))
    else:
        pixels = quantize(frame.color, bool(job.srgb), job.bits)
    chunks = colour_chunks(bool(job.srgb)) + [coverage_chunk(frame.mask)]
    return encode_png(pixels, chunks, compression)


def digest(data: bytes) -> str:
    """SHA-256 hex of ``data`` (what the sidecar records)."""
    return hashlib.sha256(data).hexdigest()


def write(path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically, without fsync (see the module docs)."""
    atomic_write(Path(path), lambda f: f.write(data), sync=False)


def sync() -> None:
    """Flush every written file to disk (``os.sync``; nothing where the OS has none)."""
    if hasattr(os, "sync"):
        os.sync()
