"""RenderOptions: the one list of a frame's options, and the public faces that must match it."""
from __future__ import annotations

import dataclasses
import inspect

import pytest

import glshade as gs
from glshade.plan.options import PLAN_FIELDS, RenderOptions


def _fields() -> dict[str, object]:
    return {f.name: f.default for f in dataclasses.fields(RenderOptions)}


@pytest.mark.parametrize("face", ["Renderer.render", "render_reference"])
def test_the_public_faces_list_exactly_the_options_with_their_defaults(face):
    func = gs.Renderer.render if face == "Renderer.render" else gs.render_reference
    params = inspect.signature(func).parameters
    keywords = {name: p.default for name, p in params.items()
                if name not in ("self", "scene", "size", "options")}
    assert keywords == _fields()
    assert params["options"].default is None


def test_options_validate_once_with_the_field_named():
    with pytest.raises(gs.SceneError, match="shading"):
        RenderOptions(shading="phnog")
    with pytest.raises(gs.SceneError, match="cull"):
        RenderOptions(cull="backs")
    with pytest.raises(gs.SceneError, match="srgb: only with dtype='uint8'"):
        RenderOptions(srgb=True)
    with pytest.raises(gs.SceneError, match="depth: expected True or False"):
        RenderOptions(depth="yes")   # type: ignore[arg-type]  # the wrong type is the test
    with pytest.raises(gs.SceneError, match="did you mean 'light_lists'"):
        RenderOptions(light_list="all")   # type: ignore[call-arg]  # the typo is the test


def test_the_plan_key_ignores_what_only_changes_the_readback():
    base = RenderOptions()
    read_only = RenderOptions(depth=True, dtype="uint8", srgb=True)
    assert base.plan_key == read_only.plan_key
    for name, value in [("shading", "gouraud"), ("cull", "none"), ("specialize", False),
                        ("light_threshold", 0.25), ("max_error", 2.0), ("light_lists", "all")]:
        assert name in PLAN_FIELDS
        assert RenderOptions(**{name: value}).plan_key != base.plan_key, name
    assert hash(base) == hash(RenderOptions())


def test_of_replaces_fields_and_revalidates():
    opts = RenderOptions.of(RenderOptions(shading="flat"), depth=True)
    assert (opts.shading, opts.depth) == ("flat", True)
    with pytest.raises(gs.SceneError, match="options: expected a glshade.RenderOptions"):
        RenderOptions.of({"shading": "flat"})   # type: ignore[arg-type]  # the test


def test_render_takes_an_options_object_on_both_backends():
    scene = gs.Scene(meshes=[gs.icosphere(1)], lights=[gs.DirectionalLight()])
    opts = RenderOptions(shading="gouraud", dtype="uint8")
    for backend in ("gl", "reference"):
        frame = gs.render(scene, size=(32, 24), backend=backend, options=opts)
        assert frame.shading == "gouraud" and frame.color.dtype.name == "uint8", backend
        assert frame.color.shape == (24, 32, 3)
    with gs.Renderer(size=(32, 24)) as r:
        by_keywords = r.render(scene, "gouraud", dtype="uint8")
        by_object = r.render(scene, options=opts)
    assert (by_keywords.color == by_object.color).all()
