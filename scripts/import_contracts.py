"""import-linter contract types of glshade's own (registered in pyproject.toml).

``private_names``: inside the root package, no module uses another module's underscore names
(``_helper``; dunders such as ``__version__`` are public) -- neither imported
(``from glshade.x import _helper``) nor reached through an imported module
(``x._helper``, ``glshade.x._helper``) -- and no module imports the package root, whose public
names load lazily and so hide the real dependency from the import graph.  import-linter's
built-in contracts check which modules import which; this one reads each module's source with
``ast`` (grimp keeps only the first line of a parenthesised import, and no attribute reads).
"""
from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

from importlinter import Contract, ContractCheck, fields, output


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


class _Modules:
    """Which dotted names under ``root`` are modules, from the files (nothing is imported)."""

    def __init__(self, root: str):
        spec = importlib.util.find_spec(root)
        self.root, self.base = root, Path(spec.submodule_search_locations[0]).parent

    def is_module(self, dotted: str) -> bool:
        if dotted != self.root and not dotted.startswith(self.root + "."):
            return False
        path = self.base.joinpath(*dotted.split("."))
        return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def _dotted(node) -> str | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        return ".".join([node.id, *reversed(parts)])
    return None


def violations(module: str, origin: str, modules: _Modules) -> list[tuple[int, str]]:
    """(line, what) for each private-name use or package-root import in ``module``."""
    root = modules.root
    tree = ast.parse(Path(origin).read_text(encoding="utf-8"), origin)
    package = module if origin.endswith("__init__.py") else module.rpartition(".")[0]
    bound, found = {}, []  # local name -> the glshade module it stands for
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            source = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            if not modules.is_module(source):
                continue
            if source == root and module != root:
                found.append((node.lineno, f"imports the package root ({root}); import from "
                                           "the module that defines the name"))
            for alias in node.names:
                if modules.is_module(f"{source}.{alias.name}"):
                    bound[alias.asname or alias.name] = f"{source}.{alias.name}"
                if _is_private(alias.name) or any(_is_private(p) for p in source.split(".")):
                    found.append((node.lineno, f"imports {alias.name} from {source}"))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] != root:
                    continue
                if alias.name == root and module != root:
                    found.append((node.lineno, f"imports the package root ({root})"))
                bound[alias.asname or parts[0]] = alias.name if alias.asname else root
                if any(_is_private(p) for p in parts):
                    found.append((node.lineno, f"imports {alias.name}"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _is_private(node.attr):
            dotted = _dotted(node.value)
            if dotted is None:
                continue
            head, _, rest = dotted.partition(".")
            target = bound.get(head)
            if target and modules.is_module(".".join(filter(None, [target, rest]))):
                full = ".".join(filter(None, [target, rest]))
                if full != module:
                    found.append((node.lineno, f"uses {node.attr} of {full}"))
    return found


class PrivateNamesContract(Contract):
    """No module of ``root`` uses another module's underscore names or imports the root."""

    type_name = "private_names"
    root = fields.StringField()

    def check(self, graph, verbose: bool) -> ContractCheck:
        modules, bad = _Modules(self.root), []
        for module in sorted(m for m in graph.modules
                             if m == self.root or m.startswith(self.root + ".")):
            spec = importlib.util.find_spec(module)
            if spec is None or not (spec.origin or "").endswith(".py"):
                continue
            for line, what in violations(module, spec.origin, modules):
                bad.append(f"{module}:{line} {what}")
        return ContractCheck(kept=not bad, metadata={"bad": bad})

    def render_broken_contract(self, check: ContractCheck) -> None:
        for line in check.metadata["bad"]:
            output.print_error(line)
            output.new_line()
        output.print("Make the name public where it is defined (drop the underscore, give it a "
                     "docstring), or keep the code that needs it in the defining module. "
                     "See docs/architecture.md.")
