"""The pytest plugin's options and ini settings, generated at build time from the plugin's own
``pytest_addoption`` (:mod:`glshade.testing.plugin`), which is called here with a recorder in
place of pytest's parser."""
from __future__ import annotations


class _Recorder:
    def __init__(self):
        self.options: list[tuple[tuple[str, ...], dict]] = []
        self.ini: list[tuple[str, str, dict]] = []

    def getgroup(self, name, description="", **kwargs):
        return self

    def addoption(self, *names, **kwargs):
        self.options.append((names, kwargs))

    def addini(self, name, help, **kwargs):
        self.ini.append((name, help, kwargs))


def recorded() -> _Recorder:
    from glshade.testing import plugin

    rec = _Recorder()
    plugin.pytest_addoption(rec)
    return rec


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def page() -> str:
    """The Markdown of ``reference/pytest-options.md``."""
    rec = recorded()
    out = ["# pytest plugin options", "",
           "The command-line options and ini settings of glshade's pytest plugin (entry point "
           "`glshade`, active once glshade is installed beside pytest), generated from the "
           "plugin's `pytest_addoption` when the site is built. How to use them: "
           "[Pixel-diff tests](../pytest-plugin.md) and [Snapshots in depth](../snapshots.md).",
           "", "## Command-line options", "", "| option | meaning | default |", "|---|---|---|"]
    for names, kw in rec.options:
        flag = ", ".join(f"`{n}`" for n in names)
        if kw.get("metavar"):
            flag += f" `{kw['metavar']}`"
        text = kw.get("help", "")
        if kw.get("choices"):
            text += "; one of " + ", ".join(f"`{c}`" for c in kw["choices"])
        default = kw.get("default")
        out.append(f"| {flag} | {_cell(text)} | {f'`{default}`' if default else ''} |")
    out += ["", "## ini settings (`[tool.pytest.ini_options]`, `pytest.ini`, ...)", "",
            "| setting | meaning | default |", "|---|---|---|"]
    for name, text, kw in rec.ini:
        default = kw.get("default", "")
        out.append(f"| `{name}` | {_cell(text)} | {f'`{default}`' if default else ''} |")
    out += ["", "## Fixtures", "",
            "| fixture | what it gives |", "|---|---|",
            "| `glshade_renderer` | one renderer for the session: `render(scene_or_path, "
            "shading=\"phong\", size=None, dtype=None, **options)` returns a `gs.Frame` on the "
            "backend `--glshade-backend` picks |",
            "| `glshade_snapshot` | `assert_match(frame_or_array, name=None, format=None, "
            "tolerance=None, **fields)` against the test's stored baseline |", ""]
    return "\n".join(out)
