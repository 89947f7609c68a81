"""Fuzzing mesh files: OBJ, PLY (binary and ASCII), STL (binary and ASCII), OFF and
GLB, each truncated, overwritten with garbage, given a huge element count in its header, or
given NaN / Inf coordinates.  ``load_mesh`` either returns a Mesh whose every value is finite
or raises SceneError naming the file -- never another exception, never a hang (each example
is time-bounded).  Shrunk failures go to tests/regressions/fuzz/ and are replayed."""
import base64
import json
import re
import struct
import warnings

import numpy as np
import pytest
import trimesh
from fuzz_helpers import EXAMPLES, Tally, save_failure, saved, time_limit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import glshade as gs

FORMATS = {"obj": "obj", "ply": "ply", "ply-ascii": "ply", "stl": "stl", "stl-ascii": "stl",
           "off": "off", "glb": "glb"}
TALLY = Tally()


def _valid(fmt: str) -> bytes:
    m = trimesh.creation.icosphere(1)
    kwargs = {"encoding": "ascii"} if fmt == "ply-ascii" else {}
    ft = "stl_ascii" if fmt == "stl-ascii" else FORMATS[fmt]
    data = m.export(file_type=ft, **kwargs)
    return data.encode() if isinstance(data, str) else data


VALID = {fmt: _valid(fmt) for fmt in FORMATS}
HUGE = 4_000_000_000


def huge_count(fmt: str, data: bytes) -> bytes:
    """The header's element count replaced by 4e9 (or the format's own count field)."""
    if fmt.startswith("ply"):
        return re.sub(rb"element vertex \d+", b"element vertex %d" % HUGE, data, count=1)
    if fmt == "off":
        return re.sub(rb"^OFF\n\d+ \d+", b"OFF\n%d %d" % (HUGE, HUGE), data, count=1)
    if fmt == "stl":
        return data[:80] + struct.pack("<I", 0xFFFFFFFF) + data[84:]
    if fmt == "glb":
        return re.sub(rb'"count":\d+', b'"count":%d' % HUGE, data, count=1)
    if fmt == "obj":
        return data + b"f 1 2 %d\n" % HUGE  # an index far past the vertices
    return data  # ASCII STL has no count field


def non_finite(fmt: str, data: bytes, which: bytes, index: int) -> bytes:
    """One coordinate replaced by NaN or Inf (text formats: the token; binary: the float)."""
    if fmt in ("obj", "off", "ply-ascii", "stl-ascii"):  # a decimal on a vertex line
        lines = {"obj": rb"(?m)^v .*$", "stl-ascii": rb"(?m)^\s*vertex .*$"}.get(fmt)
        body = [(m.start(), m.group()) for m in re.finditer(lines, data)] if lines else \
            [(data.index(b"end_header\n") if fmt == "ply-ascii" else data.index(b"\n", 4),
              data[data.index(b"end_header\n") if fmt == "ply-ascii" else data.index(b"\n", 4):])]
        numbers = [(at + m.start(), at + m.end()) for at, text in body
                   for m in re.finditer(rb"-?\d+\.\d+(e[-+]?\d+)?", text)]
        start, end = numbers[index % len(numbers)]
        return data[:start] + which + data[end:]
    value = struct.pack("<f", float(which.decode()))
    if fmt == "stl":
        off = 84 + 12 + 4 * (index % 9)  # a vertex coordinate of the first triangle
    elif fmt == "ply":
        off = data.index(b"end_header\n") + len(b"end_header\n") + 4 * (index % 9)
    else:  # glb: the binary chunk starts with the positions (trimesh's layout)
        json_len = struct.unpack("<I", data[12:16])[0]
        off = 20 + json_len + 8 + 4 * (index % 9)
    return data[:off] + value + data[off + 4:]


mutation = st.one_of(
    st.tuples(st.just("truncate"), st.floats(0.0, 1.0)),
    st.tuples(st.just("garbage"), st.floats(0.0, 1.0), st.binary(min_size=1, max_size=64)),
    st.tuples(st.just("huge-count")),
    st.tuples(st.just("non-finite"), st.sampled_from([b"nan", b"inf", b"-inf"]),
              st.integers(0, 200)),
)


def mutate(fmt: str, m) -> bytes:
    data = VALID[fmt]
    if m[0] == "truncate":
        return data[:int(m[1] * len(data))]
    if m[0] == "garbage":
        at = int(m[1] * len(data))
        return data[:at] + m[2] + data[at + len(m[2]):]
    if m[0] == "huge-count":
        return huge_count(fmt, data)
    return non_finite(fmt, data, m[1], m[2])


def check(tmp_path, fmt: str, data: bytes) -> str:
    """Load the bytes as a mesh file; the outcome ("loaded" or "refused")."""
    path = tmp_path / f"fuzz.{FORMATS[fmt]}"
    path.write_bytes(data)
    with time_limit(), warnings.catch_warnings():
        warnings.simplefilter("ignore", gs.MeshWarning)
        try:
            mesh = gs.load_mesh(path)
        except gs.SceneError as exc:
            assert str(exc).startswith(str(path)) or path.name in str(exc), exc
            assert "\n" not in str(exc)
            return "refused"
    assert np.isfinite(mesh.positions).all() and np.isfinite(mesh.normals).all()
    assert mesh.triangle_count > 0
    return "loaded"


@settings(max_examples=EXAMPLES * 2, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(fmt=st.sampled_from(sorted(FORMATS)), m=mutation)
def test_fuzzed_mesh_files_load_or_are_refused(tmp_path, fmt, m):
    data = mutate(fmt, m)
    try:
        TALLY[check(tmp_path, fmt, data)] += 1
    except BaseException:
        save_failure("mesh", {"format": fmt, "mutation": repr(m),
                              "bytes_b64": base64.b64encode(data).decode()})
        raise


@pytest.mark.parametrize("fmt", sorted(FORMATS))
def test_each_format_each_hostile_corner(tmp_path, fmt):
    """The deterministic corners: the valid file loads; a huge count, a NaN, an Inf and a
    file cut in half are refused (or, where the damage leaves whole triangles, repaired)."""
    assert check(tmp_path, fmt, VALID[fmt]) == "loaded"
    if fmt != "stl-ascii":  # it has no count field
        assert check(tmp_path, fmt, huge_count(fmt, VALID[fmt])) == "refused"
    assert check(tmp_path, fmt, non_finite(fmt, VALID[fmt], b"nan", 0)) == "refused"
    assert check(tmp_path, fmt, non_finite(fmt, VALID[fmt], b"inf", 4)) == "refused"
    assert check(tmp_path, fmt, b"") == "refused"
    assert check(tmp_path, fmt, VALID[fmt][:len(VALID[fmt]) // 2]) in ("refused", "loaded")


@pytest.mark.parametrize("path", saved("mesh"), ids=lambda p: p.stem)
def test_saved_mesh_regressions(tmp_path, path):
    case = json.loads(path.read_text())
    check(tmp_path, case["format"], base64.b64decode(case["bytes_b64"]))


def teardown_module():
    print("\n" + TALLY.report("mesh files"))
