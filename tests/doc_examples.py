"""The runnable examples of README.md and docs/: fenced ``python`` and ``sh`` blocks.

A page's ``python`` blocks run in order in one namespace (as a reader pastes them into one
session) and its ``sh`` blocks line by line, in a scratch folder holding a copy of
``assets/``, with the venv's ``glshade`` first on PATH.  A block that cannot run here says why
in an HTML comment just above it (``<!-- not run: needs two machines -->``); ``text``,
``console`` and ``json`` blocks are transcripts and data, never run.  A shell line whose
comment says ``exit N`` must exit N; every other line must exit 0.  A ``python`` block that
defines ``test_`` functions is a test file of the reader's: it is saved next to a copy of
``assets/torus.toml`` (the scene such examples use) and run by pytest with
``--glshade-update``, which renders, writes the baselines and passes (comparing with stored
baselines is the pixel-diff tutorial's part).
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUN = ("python", "sh")
_FENCE = re.compile(r"^```(\S*)")
_NOT_RUN = re.compile(r"<!--\s*not run:\s*(.+?)\s*-->")
_EXIT = re.compile(r"#.*\bexit (\d+)\b")
# generated reports (make bench writes them): their blocks are records, not examples
GENERATED = ("docs/bench/", "docs/brdf/")


@dataclass
class Block:
    path: str
    line: int          # 1-based line of the opening fence
    lang: str
    code: str
    not_run: str | None


def blocks(path: Path) -> list[Block]:
    """Every fenced block of ``path`` (a Markdown file)."""
    out: list[Block] = []
    lines = path.read_text(encoding="utf-8").split("\n")
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, lang = i, m.group(1).split("{")[0].lower()
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        before = next((ln for ln in reversed(lines[:start]) if ln.strip()), "")
        skip = _NOT_RUN.search(before)
        out.append(Block(str(path.relative_to(ROOT)), start + 1, lang, "\n".join(lines[i + 1:j])
                         + "\n", skip.group(1) if skip else None))
        i = j + 1
    return out


def runnable(path: Path) -> list[Block]:
    """The blocks of ``path`` that run: ``python`` and ``sh`` ones not marked "not run" and
    not a tutorial's ``--8<--`` include of its script (tests/docs/test_tutorials.py runs
    those scripts whole)."""
    return [b for b in blocks(path) if b.lang in RUN and b.not_run is None
            and not all(line.startswith("--8<--") for line in b.code.split("\n") if line)]


def pages() -> list[Path]:
    """README.md and every page under docs/ but the generated reports."""
    found = [ROOT / "README.md"] + sorted((ROOT / "docs").rglob("*.md"))
    return [p for p in found if not str(p.relative_to(ROOT)).startswith(GENERATED)]


def scratch(tmp: Path) -> Path:
    """A folder with a copy of assets/, where examples run."""
    shutil.copytree(ROOT / "assets", tmp / "assets")
    return tmp


def environment() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    return env


def shell_commands(code: str) -> list[str]:
    """The commands of a shell block: one per line, backslash continuations joined."""
    out, cur = [], ""
    for line in code.split("\n"):
        if line.rstrip().endswith("\\"):
            cur += line.rstrip()[:-1] + " "
            continue
        cur += line
        if cur.strip() and not cur.strip().startswith("#"):
            out.append(cur)
        cur = ""
    return out


# glshade commands that run in this process (as ``glshade.cli.main.main(argv)``: no interpreter
# start per line); batch starts worker processes and view a server, so they get a shell
IN_PROCESS_EXCEPT = ("batch", "view")


def _in_process(command: str) -> list[str] | None:
    """The arguments of a plain ``glshade ...`` line (no pipes or redirections), else None."""
    if re.search(r"[|&;<>$`]", command.split("#", 1)[0]):
        return None
    words = shlex.split(command, comments=True)
    if len(words) >= 2 and words[0] == "glshade" and words[1] not in IN_PROCESS_EXCEPT:
        return words[1:]
    return None


def _run_glshade(argv: list[str], cwd: Path) -> tuple[int, str]:
    from glshade.cli.main import main

    out = io.StringIO()
    old = Path.cwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            try:
                code = main(argv)
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else 1
    finally:
        os.chdir(old)
    return int(code or 0), out.getvalue()


def run_sh(block: Block, cwd: Path, timeout: float = 120) -> None:
    for command in shell_commands(block.code):
        m = _EXIT.search(command)
        want = int(m.group(1)) if m else 0
        argv = _in_process(command)
        if argv is not None:
            code, output = _run_glshade(argv, cwd)
        else:
            done = subprocess.run(command, shell=True, cwd=cwd, env=environment(),
                                  capture_output=True, text=True, timeout=timeout)
            code, output = done.returncode, done.stdout[-2000:] + "\n" + done.stderr[-2000:]
        assert code == want, (f"{block.path}:{block.line}: `{command.strip()}` exited {code}, "
                              f"not {want}\n{output[-4000:]}")


def is_test_file(block: Block) -> bool:
    return block.lang == "python" and re.search(r"^def test_", block.code, re.M) is not None


def run_pytest(block: Block, cwd: Path, timeout: float = 300) -> None:
    folder = cwd / f"tests_line{block.line}"
    folder.mkdir()
    shutil.copy(ROOT / "assets" / "torus.toml", folder / "torus.toml")
    (folder / "test_example.py").write_text(block.code)
    # glshade's plugin alone: the test venv's other plugins (hypothesis: 1-3 s) add only time
    env = dict(environment(), PYTEST_DISABLE_PLUGIN_AUTOLOAD="1")
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           "-p", "glshade.testing.plugin", "--glshade-update", folder.name],
                          cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, (f"{block.path}:{block.line}: pytest --glshade-update exited "
                                  f"{done.returncode}\n{done.stdout[-3000:]}")
    assert list(folder.rglob("__baselines__/*/*.png")), "the example wrote no baseline"


def run_python(block: Block, namespace: dict, cwd: Path) -> None:
    old = Path.cwd()
    os.chdir(cwd)
    try:
        exec(compile(block.code, f"{block.path}:{block.line}", "exec"), namespace)
    finally:
        os.chdir(old)


def substituted(block: Block, substitutions: dict) -> Block:
    """``block`` with the test's size-reducing replacements for it applied; each must match
    (a stale replacement fails rather than silently running the full-size example)."""
    code = block.code
    for old, new in substitutions.get(block.path, ()):
        if old in code:
            code = code.replace(old, new)
    return Block(block.path, block.line, block.lang, code, block.not_run)
