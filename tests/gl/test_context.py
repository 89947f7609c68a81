"""EGL context creation: it works here (llvmpipe), and failures name the step."""
import pytest

import glshade as gs


def test_renderer_reports_the_device(renderer):
    info = renderer.info
    assert "GL_RENDERER" in info and info["GL_RENDERER"]
    assert info["GL_VERSION"].split()[0] >= "3.3"


def test_bad_device_index_names_the_step():
    with pytest.raises(gs.EGLError, match="choose EGL device") as info:
        gs.Renderer(size=(8, 8), device=99)
    assert "99" in str(info.value)


@pytest.mark.parametrize("device", [-1, "gpu0", 1.5, True])
def test_malformed_device_is_rejected_before_egl(device):
    with pytest.raises(gs.EGLError, match="device: expected"):
        gs.Renderer(size=(8, 8), device=device)


def test_argument_beats_environment(monkeypatch):
    monkeypatch.setenv("GLCONTEXT_DEVICE_INDEX", "99")
    with gs.Renderer(size=(8, 8), device=0) as r:      # the argument wins
        assert r.info["device"] == 0
    import os
    assert os.environ["GLCONTEXT_DEVICE_INDEX"] == "99"  # and the environment is restored


def test_egl_codes_are_decoded():
    from glshade.gl.context import _decode

    assert "EGL_BAD_DISPLAY" in _decode("eglInitialize failed (0x3008)")
    assert "EGL_NOT_INITIALIZED" in _decode("eglInitialize failed (0x3001)")


@pytest.mark.parametrize("size", [(0, 10), (10, -1), (1e9, 10), ("a", 3), (10,), (2.5, 3)])
def test_bad_sizes_are_rejected(size):
    with pytest.raises(gs.SceneError, match="size"):
        gs.Renderer(size=size)
    with pytest.raises(gs.SceneError, match="size"):
        gs.render_reference(gs.Scene(), "phong", size)


def test_bad_shading_and_backend(renderer):
    with pytest.raises(gs.SceneError,
                       match="shading: 'gouroud' is not one of flat, gouraud, phong"):
        renderer.render(gs.Scene(), "gouroud")
    with pytest.raises(gs.SceneError, match="backend"):
        gs.render(gs.Scene(), "phong", (8, 8), backend="vulkan")


def test_shader_compile_error_names_the_key(renderer, monkeypatch):
    from glshade.gl import glsl

    monkeypatch.setattr(glsl, "load_glsl", lambda name: "#version 330 core\nvoid main() { x; }")
    with pytest.raises(gs.ShaderError, match="shading=flat") as info:
        renderer.programs.get(gs.VariantKey(shading="flat", n_point=7))
    assert "n_point=7" in str(info.value)
