"""Bad input to the ``glshade`` command: each case gets exit code 2 and exactly the message
in the table (one line on stderr, no traceback).  Run in-process through ``cli.main``; a
few subprocess runs in test_cli.py show the same through ``python -m glshade``."""
from pathlib import Path

import numpy as np
import pytest

from glshade.cli.main import main
from glshade.frame import Frame

MESH_OK = '[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 1\n'
PRESETS = ("metal, plastic, planet, gold, brass, copper, bronze, silver, chrome, red plastic, "
           "green plastic, blue plastic, cyan plastic, yellow plastic, white plastic, "
           "grey plastic, black plastic")
COLOURS = "gold, brass, copper, bronze, silver, chrome, red, green, blue, cyan, yellow, white, " \
          "grey, black"
ICO_KEYS = "material, matrix, name, normals, primitive, radius, rotate, scale, subdivisions, " \
           "translate"
ANY_MESH_KEYS = "divisions, file, file_materials, major_radius, major_sections, material, " \
    "matrix, minor_radius, " \
    "minor_sections, name, normals, primitive, radius, rings, rotate, scale, segments, size, " \
    "subdivisions, translate, vertex_colors"

# (id, file name, file text, expected message after "glshade: error: {path}")
SCENE_CASES = [
    ("light-kind-typo", "s.toml", MESH_OK + '[[lights]]\nkind = "point"\n[[lights]]\n'
     'kind = "spott"\n', ": lights[1].kind: 'spott' is not one of point, directional, spot; "
     "did you mean 'spot'?"),
    ("light-kind-missing", "s.toml", MESH_OK + '[[lights]]\nposition = [0, 0, 1]\n',
     ": lights[0].kind: missing; one of point, directional, spot"),
    ("light-unknown-key", "s.toml", MESH_OK + '[[lights]]\nkind = "spot"\ncutof = 20\n',
     ": lights[0].cutof: unknown key (did you mean 'cutoff'?); allowed: attenuation, cutoff, "
     "direction, exponent, intensity, kind, position, range"),
    ("attenuation-zero", "s.toml", MESH_OK + '[[lights]]\nkind = "point"\n'
     'attenuation = [0, 0, 0]\n', ": lights[0].attenuation: all three terms are 0; use "
     "(1, 0, 0) for no falloff or (0, 0, 1) for inverse-square"),
    ("top-level-typo", "s.toml", 'ambiant = 0.2\n' + MESH_OK,
     ": ambiant: unknown key (did you mean 'ambient'?); allowed: ambient, background, camera, "
     "lights, meshes, shading, size, specular_model, two_sided"),
    ("toml-syntax", "s.toml", 'ambient = \n' + MESH_OK, ":1:11: TOML syntax error: Invalid value "
     "in `ambient =`; fix: put a value after '=': a number (0.15), a string in double quotes "
     '("plastic"), true or false, an array ([0, 0, 4]) or an inline table ({ preset = "gold" })'),
    ("toml-duplicate", "s.toml", MESH_OK + 'subdivisions = 2\n',
     ":4:17: TOML syntax error: Cannot overwrite a value in `subdivisions = 2`; fix: "
     "'subdivisions' is already set in this table: keep one (each [[meshes]] or [[lights]] "
     "header starts a new entry)"),
    ("json-syntax", "s.json", '{\n  "ambient": 0.2,\n}\n',
     ":3:1: JSON syntax error: Expecting property name enclosed in double quotes in `}`; fix: "
     "remove the comma before '}': JSON allows no trailing comma"),
    ("json-duplicate", "s.json", '{"ambient": 0.2, "ambient": 0.3, "meshes": []}',
     ":1:1: JSON: duplicate key 'ambient' in the object that starts here; keep one"),
    ("json-duplicate-nested", "s.json",
     '{"meshes": [\n  {"primitive": "plane",\n   "material": {"diffuse_map": "a.png",\n'
     '                "diffuse_map": "b.png"}}]}',
     ":3:16: JSON: duplicate key 'diffuse_map' in the object that starts here; keep one"),
    ("no-meshes", "s.toml", 'ambient = 0.2\n',
     ": meshes: the scene has no meshes; add at least one [[meshes]] table"),
    ("meshes-not-array", "s.toml", 'meshes = 3\n',
     ": meshes: expected an array of tables, got integer"),
    ("file-and-primitive", "s.toml", MESH_OK + 'file = "a.obj"\n',
     ": meshes[0]: needs exactly one of file (a mesh file: .obj, .ply, .stl, .off, .glb, .gltf) or "
     "primitive (icosphere, uv_sphere, torus, cube, plane)"),
    ("primitive-typo", "s.toml", '[[meshes]]\nprimitive = "icosphear"\n',
     ": meshes[0].primitive: 'icosphear' is not one of icosphere, uv_sphere, torus, cube, plane;"
     " did you mean 'icosphere'?"),
    ("subdivisions-range", "s.toml", '[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 9\n',
     ": meshes[0].subdivisions: must be in 0..7, got 9"),
    ("subdivisions-float", "s.toml", '[[meshes]]\nprimitive = "icosphere"\nsubdivisions = 2.5\n',
     ": meshes[0].subdivisions: expected a whole number, got 2.5"),
    ("primitive-wrong-key", "s.toml", MESH_OK + 'segments = 8\n',
     f": meshes[0].segments: unknown key; allowed: {ICO_KEYS}"),
    ("mesh-format", "s.toml", '[[meshes]]\nfile = "model.fbx"\n',
     ": meshes[0].file: unsupported mesh format '.fbx'; use one of .obj, .ply, .stl, .off, "
     ".glb, .gltf"),
    ("mesh-missing", "s.toml", '[[meshes]]\nfile = "missing.obj"\n',
     ": meshes[0].file: no such file: {dir}/missing.obj"),
    ("mesh-missing-near", "s.toml", '[[meshes]]\nfile = "tr.obj"\n',
     ": meshes[0].file: no such file: {dir}/tr.obj; did you mean 'tri.obj'?"),
    ("brdf-file-near", "s.toml", MESH_OK + 'material = { brdf = "velvt.npz" }\n',
     ": meshes[0].material.brdf: no such file: {dir}/velvt.npz; did you mean 'velvet.npz'?"),
    ("mesh-no-triangles", "s.toml", '[[meshes]]\nfile = "points.obj"\n',
     ": meshes[0].file: points.obj: contains no triangles"),
    ("normals-file-missing", "s.toml", '[[meshes]]\nfile = "tri.obj"\nnormals = "file"\n',
     ": meshes[0].normals: 'file' but tri has no vertex normals; use smooth or faceted"),
    ("normals-typo", "s.toml", MESH_OK + 'normals = "smoth"\n',
     ": meshes[0].normals: 'smoth' is not one of file, smooth, faceted; did you mean 'smooth'?"),
    ("preset-typo", "s.toml", MESH_OK + 'material = "gld"\n',
     f": meshes[0].material: 'gld' is not one of {PRESETS}; did you mean 'gold'?"),
    ("colour-typo", "s.toml", MESH_OK + 'material = { preset = "plastic", color = "redd" }\n',
     f": meshes[0].material.color: 'redd' is not one of {COLOURS}; did you mean 'red'?"),
    ("colour-without-preset", "s.toml", MESH_OK + 'material = { color = "red" }\n',
     ": meshes[0].material.color: needs a preset (metal, plastic or planet) to say how the "
     "colour is used"),
    ("material-negative", "s.toml", MESH_OK + 'material = { diffuse = [-0.1, 0.5, 0.5] }\n',
     ": meshes[0].material.diffuse: must be >= 0 in every component, got (-0.1, 0.5, 0.5)"),
    ("material-unknown-key", "s.toml", MESH_OK + 'material = { shinyness = 5 }\n',
     ": meshes[0].material.shinyness: unknown key (did you mean 'shininess'?); allowed: "
     "ambient, brdf, color, diffuse, diffuse_map, emissive, emissive_map, fresnel, ior, "
     "masking, normal_map, preset, roughness, shininess, specular, specular_map"),
    ("preset-and-brdf", "s.toml", MESH_OK + 'material = { preset = "gold", brdf = "velvet.npz" }\n',
     ": meshes[0].material: preset and brdf cannot be combined: brdf replaces the diffuse and "
     "specular terms the preset sets, leaving only its ambient; drop preset (set ambient or "
     "emissive if needed) or drop brdf"),
    ("shininess-with-brdf", "s.toml", MESH_OK + 'material = { brdf = "velvet.npz", '
     'shininess = 8 }\n',
     ": meshes[0].material.shininess: has no effect with brdf (the BRDF replaces diffuse, "
     "specular, shininess, roughness, ior, fresnel, masking); drop shininess or drop brdf"),
    ("matrix-and-translate", "s.toml", MESH_OK + 'translate = [1, 0, 0]\nmatrix = [[1, 0, 0, 0],'
     ' [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n', ": meshes[0].matrix: cannot be combined "
     "with translate; use a matrix or translate / rotate / scale"),
    ("matrix-not-affine", "s.toml", MESH_OK + 'matrix = [[1, 0, 0, 0], [0, 1, 0, 0], '
     '[0, 0, 1, 0], [0, 0, 1, 1]]\n', ": meshes[0].matrix: last row must be (0, 0, 0, 1) "
     "(affine transforms only)"),
    ("matrix-shape", "s.toml", MESH_OK + 'matrix = [[1, 0], [0, 1]]\n',
     ": meshes[0].matrix: expected shape (4, 4), got (2, 2)"),
    ("scale-zero", "s.toml", MESH_OK + 'scale = [0, 1, 1]\n',
     ": meshes[0].scale: must not be 0 in any component, got (0.0, 1.0, 1.0)"),
    ("camera-fov", "s.toml", MESH_OK + '[camera]\nfov_y = 200\n',
     ": camera.fov_y: must be <= 179, got 200"),
    ("camera-projection", "s.toml", MESH_OK + '[camera]\nprojection = "ortho"\n',
     ": camera.projection: 'ortho' is not one of perspective, orthographic"),
    ("camera-unknown-key", "s.toml", MESH_OK + '[camera]\nfov = 30\n',
     ": camera.fov: unknown key (did you mean 'fov_y'?); allowed: depth, eye, far, fit, fov_y, "
     "height, near, projection, target, up"),
    ("camera-eye-string", "s.json", '{"camera": {"eye": "abc"}, "meshes": [{"primitive": '
     '"cube"}]}', ": camera.eye: expected 3 numbers, got 'abc'"),
    ("two-sided-string", "s.toml", 'two_sided = "yes"\n' + MESH_OK,
     ": two_sided: expected true or false, got 'yes'"),
    ("specular-model", "s.toml", 'specular_model = "blin"\n' + MESH_OK,
     ": specular_model: 'blin' is not one of phong, blinn, cook-torrance; did you mean 'blinn'?"),
    ("size-zero", "s.toml", 'size = [0, 10]\n' + MESH_OK,
     ": size: width and height must be whole numbers in 1..16384, got [0, 10]"),
    ("scene-extension", "s.yaml", 'meshes: []\n',
     ": unsupported file extension '.yaml'; use a scene file (.toml, .json) or a mesh file "
     "(.obj, .ply, .stl, .off, .glb, .gltf)"),
    ("mesh-key-typo", "s.toml", '[[meshes]]\nflie = "cube.obj"\n',
     ": meshes[0].flie: unknown key (did you mean 'file'?); allowed: " + ANY_MESH_KEYS),
    ("light-key-typo-before-kind", "s.toml", MESH_OK + '[[lights]]\nkidn = "point"\n',
     ": lights[0].kidn: unknown key (did you mean 'kind'?); allowed: attenuation, cutoff, "
     "direction, exponent, intensity, kind, position, range"),
    ("fit-camera-key-typo", "s.toml", MESH_OK + '[camera]\nfit = true\nmargn = 0.1\n',
     ": camera.margn: unknown key (did you mean 'margin'?); allowed: depth, direction, fit, "
     "fov_y, margin, projection, up"),
    ("not-utf8", "s.toml", b'ambient = 0.2\n# \xff\n',
     ": not UTF-8 text (byte 16)"),
]


@pytest.fixture
def scene_dir(tmp_path):
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "points.obj").write_text("v 0 0 0\nv 1 0 0\n")
    (tmp_path / "velvet.npz").write_bytes(b"")   # only its name matters (brdf-file-near)
    return tmp_path


def run_bad(argv, capsys) -> str:
    """Run ``argv``; it must exit 2 with one line on stderr.  Returns that line."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert code == 2, (code, out, err)
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err.rstrip("\n")


@pytest.mark.parametrize("case", SCENE_CASES, ids=[c[0] for c in SCENE_CASES])
def test_bad_scene_file(case, scene_dir, tmp_path, capsys):
    _, name, text, expected = case
    path = scene_dir / name
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    out = tmp_path / "out.png"
    line = run_bad(["render", path, "-o", out], capsys)
    assert line == f"glshade: error: {path}" + expected.replace("{dir}", str(scene_dir))
    assert not out.exists()


def _png(path, shape=(4, 4), bits=8):
    Frame(color=np.full(shape + (3,), 0.5, np.float32), mask=np.ones(shape, bool)).save(
        path, bits=bits)
    return path


# (id, argv builder (tmp_path -> argv), expected message with {t} for tmp_path)
OPTION_CASES = [
    ("scene-missing", lambda t: ["render", t / "none.toml"], "{t}/none.toml: no such scene file"),
    ("output-extension", lambda t: ["render", t / "s.toml", "-o", t / "out.txt"],
     "-o: {t}/out.txt: unsupported extension '.txt'; use .png or .npy"),
    ("output-folder", lambda t: ["render", t / "s.toml", "-o", t / "s.toml" / "x.png"],
     "-o: {t}/s.toml/x.png: cannot create folder {t}/s.toml (File exists)"),
    ("bits-npy", lambda t: ["render", t / "s.toml", "--bits", "16", "-o", t / "x.npy"],
     "--bits: applies to PNG outputs only, and {t}/x.npy is .npy (always float32 linear); "
     "drop --bits, or add -o NAME.png"),
    ("output-twice", lambda t: ["render", t / "s.toml", "-o", t / "x.png", "-o", t / "x.png"],
     "-o: {t}/x.png: given twice"),
    ("size-too-big", lambda t: ["render", t / "s.toml", "--size", "20000x20", "-o", t / "x.png"],
     "size: width and height must be whole numbers in 1..16384, got (20000, 20)"),
    ("reference-samples", lambda t: ["render", t / "s.toml", "--backend", "reference",
                                     "--samples", "4", "-o", t / "x.png"],
     "--samples: the reference backend draws aliased images only (samples 1)"),
    ("turntable-zero", lambda t: ["render", t / "s.toml", "--turntable", "0", "-o", t / "x.gif"],
     "--turntable: expected a number of views in 1..3600, got 0"),
    ("turntable-fps", lambda t: ["render", t / "s.toml", "--turntable", "3", "--fps", "0",
                                 "-o", t / "x.gif"], "--fps: expected 0 < fps <= 100, got 0"),
    ("compare-output", lambda t: ["compare", t / "s.toml", "-o", t / "c.jpg"],
     "-o: {t}/c.jpg: unsupported extension '.jpg'; use .png"),
    ("diff-16-bit-grey", lambda t: ["diff", _grey16(t / "a.png"), _png(t / "b.png")],
     "A: {t}/a.png: 16-bit PNG of colour type 0; glshade reads 16-bit RGB or RGBA, not "
     "interlaced (or save the image as .npy)"),
    ("diff-not-png", lambda t: ["diff", _text(t / "a.png", "hello"), _png(t / "b.png")],
     "A: {t}/a.png: not a PNG file"),
    ("diff-pickle", lambda t: ["diff", _pickled(t / "a.npy"), _png(t / "b.png")],
     "A: {t}/a.npy: not a plain .npy array (Object arrays cannot be loaded when "
     "allow_pickle=False)"),
    ("diff-shape", lambda t: ["diff", _npy(t / "a.npy", np.zeros((4, 4))), _png(t / "b.png")],
     "A: {t}/a.npy: expected an (H, W, 3) or (H, W, 4) image, got shape (4, 4)"),
    ("diff-missing", lambda t: ["diff", t / "none.png", _png(t / "b.png")],
     "A: {t}/none.png: no such file"),
    ("diff-max-levels", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"),
                                   "--max-levels", "-1"],
     "--max-levels: expected a whole number >= 0, got -1"),
    ("diff-fraction", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"),
                                 "--max-fraction-above-0", "5"],
     "--max-fraction-above-0: expected a fraction in 0..1 (0.0005 is 0.05 %), got 5.0"),
    ("diff-old-tolerance", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"),
                                      "--tolerance", "1"],
     "--tolerance: replaced by the Tolerance options: --max-levels and "
     "--silhouette-max-levels (and --max-fraction-above-0)"),
    ("diff-mask-shape", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"), "--mask",
                                   _npy(t / "m.npy", np.ones((3, 3)))],
     "--mask: {t}/m.npy: shape (3, 3) does not match the images (4, 4)"),
    ("diff-heatmap-is-input", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"),
                                         "--heatmap", t / "a.png"],
     "--heatmap: {t}/a.png: is an input of this command; glshade never overwrites its inputs, "
     "choose another name"),
    ("diff-heatmap-hardlink", lambda t: ["diff", _png(t / "a.png"), _png(t / "b.png"),
                                         "--heatmap", _link(t / "a.png", t / "h.png")],
     "--heatmap: {t}/h.png: is an input of this command; glshade never overwrites its inputs, "
     "choose another name"),
]


def _grey16(path):
    from PIL import Image

    Image.fromarray(np.zeros((4, 4), np.uint16)).save(path)   # Pillow writes I;16 as 16-bit
    return path


def _text(path, text):
    path.write_text(text)
    return path


def _npy(path, arr):
    np.save(path, arr)
    return path


def _pickled(path):
    np.save(path, np.array([{"x": 1}], dtype=object), allow_pickle=True)
    return path


def _link(src, dst):
    dst.hardlink_to(src)
    return dst


@pytest.mark.parametrize("case", OPTION_CASES, ids=[c[0] for c in OPTION_CASES])
def test_bad_option(case, tmp_path, capsys):
    _, argv, expected = case
    (tmp_path / "s.toml").write_text(MESH_OK)
    line = run_bad(argv(tmp_path), capsys)
    assert line == "glshade: error: " + expected.replace("{t}", str(tmp_path))


@pytest.mark.parametrize("argv, expected", [
    (["render"], "the following arguments are required: SCENE_OR_MESH"),
    (["render", "s.toml", "--size", "0x5"],
     "argument --size: expected WIDTHxHEIGHT in pixels (e.g. 640x480), got '0x5'"),
    # argparse quotes the choices or not depending on the Python version
    (["render", "s.toml", "--shading", "gouroud"], "argument --shading: invalid choice: 'gouroud'"),
    (["bench", "sped"], "argument which: invalid choice: 'sped'"),
    (["frobnicate"], "argument COMMAND: invalid choice: 'frobnicate'"),
])
def test_bad_usage_exits_2(argv, expected, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("glshade") and len(err.splitlines()) == 1, err  # one line, no usage
    assert expected in err and err.rstrip().endswith("--help)"), err


def test_table_has_enough_cases():
    assert len(SCENE_CASES) + len(OPTION_CASES) >= 20


def test_bad_input_with_debug_shows_the_traceback(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text('[[meshes]]\nprimitive = "icosphear"\n')
    assert main(["--debug", "render", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" in err and err.rstrip().endswith("is not one of icosphere, uv_sphere, "
                                                        "torus, cube, plane; did you mean "
                                                        "'icosphere'?")
    assert not Path("s.png").exists()
