"""Fuzzing job manifests: generated JSON Lines -- valid jobs, jobs with wrong types,
unknown keys, bad sizes, outputs that clash or point at inputs, cut or garbled lines, blank
lines -- are validated by ``load_manifest``: it returns every job, or raises ManifestError
whose every message starts ``MANIFEST:LINE:`` with the number of a line that exists; never
another exception or a hang.  ``glshade batch`` on a refused manifest exits 2 with the same
messages and writes nothing.  Shrunk failures go to tests/regressions/fuzz/ and are replayed."""
import json
import re
import tempfile
from pathlib import Path

import pytest
from fuzz_helpers import EXAMPLES, Tally, save_failure, saved, time_limit
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from glshade.batch.manifest import ManifestError, load_manifest
from glshade.cli.main import main
from glshade.io.schema import printable

TALLY = Tally()
SCENE = {"meshes": [{"primitive": "icosphere", "subdivisions": 1}]}
junk = st.recursive(st.one_of(st.integers(-10**9, 10**9), st.floats(), st.text(max_size=6),
                              st.booleans(), st.none()),
                    lambda inner: st.one_of(st.lists(inner, max_size=3),
                                            st.dictionaries(st.text(max_size=4), inner,
                                                            max_size=3)), max_leaves=6)


def often(strategy):
    return st.integers(0, 9).flatmap(lambda i: junk if i == 7 else strategy)


job = st.fixed_dictionaries(
    {"scene": often(st.sampled_from(["scene.toml", "scene.toml", "missing.toml", "jobs.jsonl"])
                    | st.just(SCENE)),
     "output": often(st.from_regex(r"out/[a-c]{1,2}\.(png|npy|jpg)", fullmatch=True)
                     | st.sampled_from(["scene.toml", "out", "../x.png"]))},
    optional={"size": often(st.lists(st.integers(1, 64), min_size=2, max_size=2)
                            | st.just([20000, 20000]) | st.just([16384, 16384])),
              "shading": often(st.sampled_from(["phong", "gouraud", "flat", "auto", "phnog"])),
              "bits": often(st.sampled_from([8, 16, 12])), "srgb": often(st.booleans()),
              "camera": often(st.fixed_dictionaries({}, optional={
                  "fov_y": st.floats(1, 500), "eye": st.lists(st.floats(-5, 5), min_size=3,
                                                              max_size=3)})),
              "material": often(st.sampled_from(["gold", "silver", "nope"])),
              "ambient": often(st.floats(0, 1)), "sise": junk})
line = st.one_of(job.map(json.dumps), job.map(json.dumps), job.map(json.dumps),
                 st.tuples(job.map(json.dumps), st.floats(0, 1)).map(
                     lambda t: t[0][:int(t[1] * len(t[0]))]),   # a cut line
                 st.just(""), st.just("   "), st.text(max_size=10), junk.map(json.dumps))


def check(lines: list, capsys) -> str:
    folder = Path(tempfile.mkdtemp(prefix="glshade-fuzz-"))
    (folder / "scene.toml").write_text('[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 1\n')
    m = folder / "jobs.jsonl"
    m.write_text("".join(x.replace("\n", " ") + "\n" for x in lines))
    existing = {n for n, x in enumerate(lines, 1) if x.strip()}  # lines end at "\n" only
    try:
        with time_limit():
            jobs = load_manifest(m)
    except ManifestError as exc:
        assert exc.errors
        if not existing:  # a whole-file problem: the file, no line
            assert exc.errors == [f"{m}: no jobs (one JSON object per line)"], exc.errors
        for e in exc.errors if existing else ():
            found = re.match(rf"^{re.escape(str(m))}:(\d+):", e)
            assert found and int(found.group(1)) in existing, e
        assert main(["batch", str(m), "--no-progress"]) == 2
        err = capsys.readouterr().err
        # the CLI escapes what is not printable in each line (schema.printable), so a control
        # character from the file cannot split a line of the message
        shown = "\n".join(printable(line) for line in exc.errors[0].split("\n"))
        assert err.startswith("glshade: error: ") and shown in err, err
        assert sorted(p.name for p in folder.iterdir()) == ["jobs.jsonl", "scene.toml"]
        return "refused"
    if not existing:
        raise AssertionError("an empty manifest was accepted")
    assert len(jobs) == len(existing) and {j.line for j in jobs} == existing
    return "valid"


@settings(max_examples=EXAMPLES * 2, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(lines=st.lists(line, min_size=0, max_size=6))
def test_fuzzed_manifests_validate_or_name_their_lines(capsys, lines):
    try:
        TALLY[check(lines, capsys)] += 1
    except BaseException:
        save_failure("manifest", {"lines": lines})
        raise


@pytest.mark.parametrize("path", saved("manifest"), ids=lambda p: p.stem)
def test_saved_manifest_regressions(capsys, path):
    check(json.loads(path.read_text())["lines"], capsys)


def test_an_empty_manifest_names_the_file(capsys):
    assert check([], capsys) == "refused" and check(["", " "], capsys) == "refused"


def teardown_module():
    print("\n" + TALLY.report("manifests"))
