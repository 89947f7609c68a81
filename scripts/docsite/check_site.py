"""Check a built site (``make docs`` runs this after ``mkdocs build --strict``): every name of
``glshade.__all__`` and every public name of the documented subpackages has an entry (an
HTML anchor mkdocstrings made) in the API pages, every ``glshade`` subcommand a section of
the CLI page, and every image a page shows exists.  Exits 1 listing what is missing."""
from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
api_pages, cli_page = (importlib.import_module(n) for n in ("api_pages", "cli_page"))


def problems(site: Path) -> list[str]:
    out = []
    ids: set[str] = set()
    for page in (site / "api").glob("*.html"):
        ids |= set(re.findall(r'id="([\w.]+)"', page.read_text(encoding="utf-8")))
    for name, module in api_pages.top_level_names():
        if f"{module}.{name}" not in ids:
            out.append(f"api: no entry for glshade.{name} ({module}.{name})")
    for package in api_pages.SUBPACKAGES:
        pkg = importlib.import_module(package)
        for name in api_pages.public_names(package):
            home = getattr(getattr(pkg, name), "__module__", package)
            if f"{package}.{name}" not in ids and f"{home}.{name}" not in ids:
                out.append(f"api: no entry for {package}.{name}")
    cli = (site / "reference" / "cli.html").read_text(encoding="utf-8")
    for name in cli_page.subcommand_names():
        if f'id="glshade-{name}"' not in cli:
            out.append(f"cli: no section for glshade {name}")
    for page in site.rglob("*.html"):
        for src in re.findall(r'<img [^>]*src="([^"]+)"', page.read_text(encoding="utf-8")):
            if not re.match(r"^[a-z]+:", src) and not (page.parent / src).resolve().is_file():
                out.append(f"{page.relative_to(site)}: image {src} is missing")
    return out


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    site = Path(argv[0] if argv else "build/site")
    found = problems(site)
    for line in found:
        print(f"site check: {line}", file=sys.stderr)
    print(f"site check: {site}: {'ok' if not found else f'{len(found)} problem(s)'}",
          file=sys.stderr if found else sys.stdout)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
