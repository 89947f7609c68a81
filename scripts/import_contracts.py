"""import-linter contract types of glshade's own (registered in pyproject.toml).

``private_names``: no module imports an underscore name (``_helper``; dunders such as
``__version__`` are public) from another module of the same root package.  import-linter's
built-in contracts check which modules import which; this one checks *what* they import, by
reading each importing module's source with ``ast`` (grimp's line contents hold only the first
line of a parenthesised import).
"""
from __future__ import annotations

import ast
import importlib.util

from importlinter import Contract, ContractCheck, fields, output


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(module: str, root: str) -> list[tuple[int, str, str]]:
    """(line, imported module, name) for each underscore name that ``module`` imports from
    another module under ``root``."""
    spec = importlib.util.find_spec(module)
    if spec is None or not spec.origin or not spec.origin.endswith(".py"):
        return []
    with open(spec.origin, encoding="utf-8") as f:
        tree = ast.parse(f.read(), spec.origin)
    package = module if spec.origin.endswith("__init__.py") else module.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            source = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            if source != root and not source.startswith(root + "."):
                continue
            for alias in node.names:
                if _is_private(alias.name) and source != module:
                    found.append((node.lineno, source, alias.name))
                elif any(_is_private(part) for part in source.split(".")):
                    found.append((node.lineno, source, alias.name))
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == root and any(_is_private(p) for p in parts):
                    found.append((node.lineno, alias.name, "*"))
    return found


class PrivateNamesContract(Contract):
    """No module of ``root`` imports another module's underscore names."""

    type_name = "private_names"
    root = fields.StringField()

    def check(self, graph, verbose: bool) -> ContractCheck:
        bad = []
        for module in sorted(m for m in graph.modules
                             if m == self.root or m.startswith(self.root + ".")):
            for line, source, name in private_imports(module, self.root):
                bad.append(f"{module}:{line} imports {name} from {source}")
        return ContractCheck(kept=not bad, metadata={"bad": bad})

    def render_broken_contract(self, check: ContractCheck) -> None:
        for line in check.metadata["bad"]:
            output.print_error(line)
            output.new_line()
        output.print("Make the name public where it is defined (drop the underscore, give it a "
                     "docstring), or keep the code that needs it in the defining module.")
