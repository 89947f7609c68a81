"""glshade.typing's Literal types list exactly what the validating code accepts."""
from __future__ import annotations

import typing

import pytest

from glshade import typing as gt
from glshade.model.camera import DEPTH_MODES, PROJECTIONS
from glshade.model.material import SPECULAR_MODELS
from glshade.model.scene import SHADING_CHOICES, SHADINGS
from glshade.plan.culling import CULL_MODES
from glshade.render import BACKENDS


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
