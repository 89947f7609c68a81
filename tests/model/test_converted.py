"""Converted fields (glshade/model/converted.py): what the caller passes is validated and stored
in its clean form, and the dataclasses keep their copy, compare, hash and pickle behaviour."""
import copy
import dataclasses
import pickle

import numpy as np
import pytest

import glshade as gs
from glshade.model.converted import REQUIRED, Converted


def _values():
    return [gs.PointLight(position=[1, 2, 3], intensity=0.5, range=4),
            gs.DirectionalLight(direction=(0, 0, -2), intensity=np.array([1, 2, 3])),
            gs.SpotLight(cutoff=30, exponent=2, intensity=0.25),
            gs.Material(ambient=0.2, diffuse=[0.1, 0.2, 0.3], shininess=8),
            gs.Camera(eye=np.array([0, 1, 4]), fov_y=30),
            gs.Scene(lights=gs.PointLight(), ambient=0.1, background=1)]


def test_callers_forms_are_stored_as_float_tuples():
    light = gs.PointLight(intensity=0.0, range=3)
    assert light.intensity == (0.0, 0.0, 0.0) and type(light.intensity[0]) is float
    assert light.range == 3.0 and type(light.range) is float
    assert gs.DirectionalLight(direction=(0, 0, -2)).direction == (0.0, 0.0, -1.0)
    assert gs.Camera(eye=np.array([0, 1, 4])).eye == (0.0, 1.0, 4.0)
    scene = gs.Scene(lights=gs.PointLight(), ambient=0.1)
    assert scene.lights == (gs.PointLight(),) and scene.ambient == (0.1, 0.1, 0.1)
    assert scene.meshes == ()


@pytest.mark.parametrize("value", _values(), ids=lambda x: type(x).__name__)
def test_pickle_copy_replace_and_vars_round_trip(value):
    given = {f.name: v for f in dataclasses.fields(value) if f.init
             for v in (vars(value)[f.name],)}      # init=False fields (camera_fitted) are derived
    for twin in (pickle.loads(pickle.dumps(value)), copy.copy(value), copy.deepcopy(value),
                 dataclasses.replace(value), type(value)(**given)):
        assert twin == value and hash(twin) == hash(value) and repr(twin) == repr(value)
    assert set(vars(value)) == {f.name for f in dataclasses.fields(value)}


def test_replace_converts_and_validates_again():
    light = dataclasses.replace(gs.PointLight(), intensity=2)
    assert light.intensity == (2.0, 2.0, 2.0)
    with pytest.raises(gs.SceneError, match=r"^intensity: must be >= 0"):
        dataclasses.replace(light, intensity=-1)
    with pytest.raises(gs.SceneError, match=r"^camera\.fov_y: must be <= 179"):
        dataclasses.replace(gs.Camera(), fov_y=200)


def test_fields_stay_frozen_and_keep_their_defaults():
    light = gs.SpotLight()
    with pytest.raises(dataclasses.FrozenInstanceError):
        light.intensity = (1.0, 1.0, 1.0)
    defaults = {f.name: f.default for f in dataclasses.fields(gs.SpotLight)}
    assert defaults == {"position": (0.0, 0.0, 5.0), "direction": (0.0, 0.0, -1.0),
                        "intensity": (1.0, 1.0, 1.0), "attenuation": (1.0, 0.0, 0.0),
                        "cutoff": 25.0, "exponent": 8.0, "range": None}
    assert gs.PointLight.intensity == (1.0, 1.0, 1.0)      # class access: the default


def test_a_required_converted_field_has_no_default():
    with pytest.raises(TypeError, match="values"):
        gs.BrdfTable()          # (mypy takes the descriptor for a default, Python does not)
    assert dataclasses.fields(gs.BrdfTable)[0].default is dataclasses.MISSING


def test_descriptor_on_a_plain_dataclass():
    calls = []

    def twice(value: int, path: str) -> int:
        calls.append(path)
        return 2 * value

    @dataclasses.dataclass
    class Doubled:
        n: Converted[int, int] = Converted(REQUIRED, twice, path="doubled.n")
        m: Converted[int, int] = Converted(1, twice)

    d = Doubled(3)
    assert (d.n, d.m) == (6, 2) and calls == ["doubled.n", "m"]
    d.m = 5
    assert d.m == 10
    with pytest.raises(AttributeError, match="'m'"):
        Doubled.__dict__["m"].__get__(object.__new__(Doubled))     # never set
