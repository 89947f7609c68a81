"""A mistyped keyword argument of a glshade class names the class, the argument and the
closest field; it is a SceneError (the CLI's one line) and still a TypeError (Python's)."""
import dataclasses

import numpy as np
import pytest

import glshade as gs

CASES = [
    (lambda: gs.Material(shinines=3), "Material: unknown argument 'shinines' (did you mean "
                                      "'shininess'?); allowed: emissive, ambient, diffuse, "
                                      "specular, shininess, roughness, ior, fresnel, masking, "
                                      "brdf"),
    (lambda: gs.Camera(fov=30), "Camera: unknown argument 'fov' (did you mean 'fov_y'?)"),
    (lambda: gs.PointLight(positon=(0, 0, 1)),
     "PointLight: unknown argument 'positon' (did you mean 'position'?)"),
    (lambda: gs.DirectionalLight(intensty=1), "DirectionalLight: unknown argument 'intensty' "
                                              "(did you mean 'intensity'?)"),
    (lambda: gs.SpotLight(cutof=20), "SpotLight: unknown argument 'cutof' (did you mean "
                                     "'cutoff'?)"),
    (lambda: gs.Scene(mesh=[]), "Scene: unknown argument 'mesh' (did you mean 'meshes'?)"),
    (lambda: gs.Mesh(np.eye(3), [[0, 1, 2]], normal=None),
     "Mesh: unknown argument 'normal' (did you mean 'normals'?)"),
]


@pytest.mark.parametrize("make, expected", CASES, ids=[c[1].split(":")[0] for c in CASES])
def test_unknown_argument_says_which_and_suggests(make, expected):
    with pytest.raises(gs.SceneError) as info:
        make()
    assert isinstance(info.value, TypeError)
    assert str(info.value).startswith(expected), str(info.value)


def test_known_arguments_still_work():
    m = gs.Material(shininess=3)
    assert dataclasses.replace(m, shininess=4).shininess == 4.0
    assert gs.Camera(fov_y=30).fov_y == 30.0
    with pytest.raises(TypeError):       # positional misuse stays Python's own TypeError
        gs.Material(*range(11))
