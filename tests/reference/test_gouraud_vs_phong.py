"""Gouraud misses a highlight whose peak falls inside a triangle; Phong shows it.
Measured on a coarse sphere, and both shadings still match their own reference."""
import numpy as np

import glshade as gs


def _highlight_scene():
    mat = gs.Material(ambient=(0.12,) * 3, diffuse=(0.4,) * 3, specular=(0.5,) * 3,
                      shininess=64.0)
    # ka * Ia = 0.12, not 0.1: 0.1 * 255 = 25.5 sits exactly on a rounding boundary, where
    # GL's float32 interpolation and the float64 reference may round to either neighbour.
    sphere = gs.icosphere(1, material=mat)               # 80 faces, ~32 degree edges
    eye = np.array([0.0, 0.0, 4.0])
    p = sphere.positions[sphere.faces]
    centroids = p.mean(axis=1)
    face = int(np.argmax(centroids[:, 2] / np.linalg.norm(centroids, axis=1)))
    c = centroids[face]
    n = c / np.linalg.norm(c)                            # Phong's normal at the centroid
    v = (eye - c) / np.linalg.norm(eye - c)
    to_light = 2 * np.dot(n, v) * n - v                  # mirror direction: R.V = 1 there
    light = gs.DirectionalLight(direction=tuple(-to_light), intensity=(1.0,) * 3)
    scene = gs.Scene(meshes=[sphere], lights=[light], ambient=(1.0,) * 3,
                     camera=gs.Camera(eye=tuple(eye), fov_y=40.0))
    peak = 0.12 + 0.4 * max(np.dot(n, to_light), 0) + 0.5   # ka*Ia + kd*N.L + ks*1
    return scene, c, peak


def _pixel_of(point, renderer, scene):
    from glshade.plan.transforms import projection_matrix, translation, view_rotation

    w, h = renderer.size
    cam = scene.camera
    clip = projection_matrix(cam, w / h) @ view_rotation(cam) @ translation(
        -np.asarray(cam.eye)) @ np.append(point, 1.0)
    ndc = clip[:3] / clip[3]
    col = int((ndc[0] + 1) / 2 * w)
    row = int(h - (ndc[1] + 1) / 2 * h)
    return row, col


def test_phong_shows_the_highlight_gouraud_misses(renderer):
    scene, centroid, peak = _highlight_scene()
    phong = renderer.render(scene, "phong")
    gouraud = renderer.render(scene, "gouraud")
    for frame in (phong, gouraud):
        gs.assert_close(frame, gs.render_reference(scene, frame.shading, renderer.size))
    r, c = _pixel_of(centroid, renderer, scene)
    window = (slice(r - 3, r + 4), slice(c - 3, c + 4))
    phong_peak = phong.color[window].max()
    gouraud_there = gouraud.color[window].max()
    assert abs(phong_peak - peak) < 0.01, (phong_peak, peak)   # the analytic peak value
    # measured: Phong ~1.0, Gouraud ~0.5 here -- the 0.5 ks highlight is missing entirely
    assert phong_peak - gouraud_there > 0.4, (phong_peak, gouraud_there)
    report = gs.diff(gouraud, phong, srgb=False)
    assert report.interior.max > 100    # linear levels
