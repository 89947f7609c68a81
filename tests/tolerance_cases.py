"""A shared table of image pairs and the verdict each must get under a Tolerance: every path
that judges images (gs.diff, gs.assert_close, glshade diff, the pytest plugin) runs it."""
import numpy as np
from PIL import Image

H = W = 80          # a disk of ~2 800 interior pixels: 1 pixel off is 0.036 % of them


def _disk(centre=(40, 40), radius=30):
    r, c = np.mgrid[0:H, 0:W]
    return (r - centre[0]) ** 2 + (c - centre[1]) ** 2 <= radius ** 2


def _rgba(mask, value=120):
    img = np.zeros((H, W, 4), np.uint8)
    img[mask, :3] = value
    img[..., 3] = np.where(mask, 255, 0)
    return img


def _case(change=None, b_mask=None, tol=None, rgb_b=False):
    """(a, b, tolerance fields): a is b with ``change(a)`` applied."""
    b = _rgba(_disk() if b_mask is None else b_mask)
    a = _rgba(_disk())
    if change is not None:
        change(a)
    if rgb_b:
        b = b[..., :3].copy()
    return a, b, dict(tol or {})


def _bump(levels, *pixels):
    def change(img):
        for r, c in pixels:
            img[r, c, 1] = int(img[r, c, 1]) + levels
    return change


def _many_off_by_1(img):
    img[25:55, 38:41, 0] += 1                 # 90 interior pixels: about 3 %


# name -> ((a, b, tolerance fields), passes?)
CASES = {
    "identical": (_case(), True),
    "one interior pixel 1 level": (_case(_bump(1, (40, 40))), True),
    "one interior pixel 2 levels": (_case(_bump(2, (40, 40))), False),
    "3 % of interior at 1 level": (_case(_many_off_by_1), False),
    "3 % at 1 level, allowed 5 %": (_case(_many_off_by_1, tol={"max_fraction_above_0": 0.05}),
                                    True),
    "interior 2 levels, allowed": (_case(_bump(2, (40, 40)), tol={"max_levels": 2}), True),
    "silhouette pixel 3 levels": (_case(_bump(3, (40, 10))), False),
    "silhouette 3 levels, allowed": (_case(_bump(3, (40, 10)),
                                           tol={"silhouette_max_levels": 3}), True),
    # (40, 11) is 1 px inside the edge: interior with a 1 px band, silhouette with a 2 px band
    "2 levels 1 px inside the edge": (_case(_bump(2, (40, 11))), False),
    "... in a 2 px band, allowed": (_case(_bump(2, (40, 11)),
                                          tol={"silhouette_width": 2,
                                               "silhouette_max_levels": 2}), True),
    "coverage shifted 1 px": (_case(b_mask=_disk(centre=(40, 41))), False),
    "coverage shifted, allowed": (_case(b_mask=_disk(centre=(40, 41)),
                                        tol={"max_coverage_mismatches": 200}), True),
    "plain RGB baseline, identical": (_case(rgb_b=True), True),
    "plain RGB baseline, 2 levels": (_case(_bump(2, (40, 40)), rgb_b=True), False),
}


def write_pair(folder, name, case):
    """Write case ``name``'s a and b as PNGs in ``folder``; returns their paths."""
    (a, b, _), _ = case
    slug = "".join(ch if ch.isalnum() else "_" for ch in name)
    pa, pb = folder / f"{slug}-a.png", folder / f"{slug}-b.png"
    Image.fromarray(a).save(pa)
    Image.fromarray(b).save(pb)
    return pa, pb


def cli_options(tol: dict) -> list[str]:
    """``glshade diff`` options for tolerance fields."""
    out = []
    for field, value in tol.items():
        out += ["--" + field.replace("_", "-"), str(value)]
    return out
