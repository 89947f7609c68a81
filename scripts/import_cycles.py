"""Count import cycles among a package's modules, from the repository root:
``python scripts/import_cycles.py [PACKAGE]`` (the checkout's package, as lint-imports reads it).

Every import counts, including the ones inside functions (a lazy import is still a dependency).
Prints each cycle (a strongly connected component of two or more modules) and the total; exits
1 if there is any.  Uses grimp, the graph library under import-linter.
"""
from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import grimp


def import_cycles(package: str) -> list[list[str]]:
    """The strongly connected components (>= 2 modules) of ``package``'s import graph."""
    graph = grimp.build_graph(package, cache_dir=None)
    modules = sorted(graph.modules)
    edges = {m: sorted(graph.find_modules_directly_imported_by(m)) for m in modules}
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    for root in modules:  # Tarjan's algorithm, iterative
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            node, i = work.pop()
            if i == 0:
                index[node] = low[node] = len(index)
                stack.append(node)
                on_stack.add(node)
            nexts = edges.get(node, [])
            if i < len(nexts):
                work.append((node, i + 1))
                child = nexts[i]
                if child not in index:
                    work.append((child, 0))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            if low[node] == index[node]:
                component = []
                while True:
                    top = stack.pop()
                    on_stack.discard(top)
                    component.append(top)
                    if top == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
    return found


def main(argv=None) -> int:
    args = sys.argv[1:] if argv is None else argv
    sys.path.insert(0, os.getcwd())  # as lint-imports does: the checkout, not an installed copy
    package = args[0] if args else "glshade"
    cycles = import_cycles(package)
    for cycle in cycles:
        print("cycle: " + " <-> ".join(cycle))
    count = len(grimp.build_graph(package, cache_dir=None).modules)
    where = Path(importlib.util.find_spec(package).origin).parent
    print(f"{len(cycles)} import cycles among {count} modules of {package} ({where})")
    return 1 if cycles else 0


if __name__ == "__main__":
    sys.exit(main())
