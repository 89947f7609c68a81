"""glshade.typing's Literal types list exactly what the validating code accepts."""
from __future__ import annotations

import typing

import pytest

from glshade import typing as gt
from glshade.model.camera import DEPTH_MODES, PROJECTIONS
from glshade.model.material import SPECULAR_MODELS
from glshade.model.scene import SHADING_CHOICES, SHADINGS
from glshade.oneshot import BACKENDS
from glshade.plan.culling import CULL_MODES


@pytest.mark.parametrize("alias, accepted", [
    (gt.Shading, SHADINGS), (gt.ShadingChoice, SHADING_CHOICES),
    (gt.SpecularModel, SPECULAR_MODELS), (gt.CullMode, CULL_MODES), (gt.Backend, BACKENDS),
    (gt.Projection, PROJECTIONS), (gt.DepthMode, DEPTH_MODES),
])
def test_literal_types_match_the_accepted_values(alias, accepted):
    assert typing.get_args(alias) == tuple(accepted)


def test_the_package_ships_its_type_information():
    from importlib.resources import files

    assert files("glshade").joinpath("py.typed").is_file()


def test_all_lists_the_lazily_loaded_names_and_each_resolves():
    import glshade

    lazy = set(glshade._LAZY)   # the table __all__ must match, by design
    assert lazy == set(glshade.__all__) - {"__version__"}
    for name in glshade.__all__:
        assert getattr(glshade, name) is not None, name


def test_every_suppression_names_its_code_and_carries_its_reason():
    """``# type: ignore[code]  # why`` and ``# noqa: CODE  # why`` (or ``(why)`` / ``-- why``):
    a bare suppression hides what it suppresses and why."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    suppression = re.compile(r"#\s*(type:\s*ignore|noqa)\b(.*)$")
    reasoned = re.compile(r"^(\[[a-z-]+(, *[a-z-]+)*\]|: *[A-Z]+[0-9]+(, *[A-Z]+[0-9]+)*)"
                          r"\s*(#|\(|--)\s*\S")
    bare = []
    for folder in ("glshade", "tests", "scripts"):
        for path in sorted((root / folder).rglob("*.py")):
            for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                m = suppression.search(line)
                if m and '"' not in line[m.start():] and not reasoned.match(m.group(2).strip()):
                    bare.append(f"{path.relative_to(root)}:{n}: {line.strip()[:90]}")
    assert not bare, "suppressions without a code or a reason:\n" + "\n".join(bare)
