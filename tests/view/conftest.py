"""Fixtures of the `glshade view` tests: one chromium for the session, the default page."""
import time

import pytest
import view_helpers as vh

import glshade as gs
from glshade.view import page as view_page


@pytest.fixture(scope="session")
def playwright():
    """Playwright's driver, once per session (its sync API cannot be started twice)."""
    with vh.sync_playwright() as p:
        yield p


@pytest.fixture(scope="session")
def browser(playwright):
    """Headless Debian chromium on Mesa llvmpipe (view_helpers.FLAGS); never skipped."""
    b = vh.launch(playwright)
    yield b
    b.close()


@pytest.fixture(scope="session")
def default_scene():
    return view_page.load_input(None).scene


@pytest.fixture(scope="session")
def default_html(default_scene, tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "view.html"
    t = time.perf_counter()
    view_page.export_html(default_scene, path, vh.SIZE)
    print(f"\nexport {time.perf_counter() - t:.2f} s, {path.stat().st_size / 1e6:.2f} MB")
    return path


@pytest.fixture(scope="module")
def page(browser, default_html):
    pg = vh.Page(browser, default_html.as_uri())
    yield pg
    pg.close()


@pytest.fixture(scope="session")
def view_renderer():
    try:
        r = gs.Renderer(size=vh.SIZE)
    except gs.EGLError as exc:
        pytest.fail(f"cannot create the headless GL renderer: {exc}", pytrace=False)
    yield r
    r.close()
