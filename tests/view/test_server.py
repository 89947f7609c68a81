"""`glshade view` as a command: the 127.0.0.1 server serves only its page (other paths 404,
`..` and foreign Host headers 403), opens the browser, stops on Ctrl-C with exit 0 and the port
released; `--export` writes one file atomically; bad input exits 2 with one line."""
import http.client
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import view_helpers as vh

import glshade as gs
from glshade.cli.main import main

ASSETS = Path(__file__).resolve().parents[2] / "assets"


def start(*argv, env=None):
    """``python -m glshade view ...`` and its URL (from the first stdout line)."""
    proc = subprocess.Popen([sys.executable, "-m", "glshade", "view", *argv],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, **(env or {})})
    line = proc.stdout.readline()
    if "serving http://127.0.0.1:" not in line:
        proc.kill()
        pytest.fail(f"no URL printed: {line!r} {proc.stderr.read()}")
    url = line.split("serving ", 1)[1].split()[0]
    return proc, url, int(url.rsplit(":", 1)[1].strip("/"))


def request(port, path, method="GET", host=None):
    """(status, body) of one raw request: http.client sends ``path`` as given (no cleanup)."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    try:
        conn.putrequest(method, path, skip_host=True)
        conn.putheader("Host", host or f"127.0.0.1:{port}")
        conn.endheaders()
        r = conn.getresponse()
        return r.status, r.read()
    finally:
        conn.close()


def stop(proc):
    """SIGINT (what Ctrl-C sends); (exit code, stdout rest, stderr)."""
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=20)
    return proc.returncode, out, err


@pytest.fixture(scope="module")
def served():
    t = time.perf_counter()
    proc, url, port = start("--no-browser")
    print(f"\nserver up in {time.perf_counter() - t:.2f} s at {url}")
    yield proc, url, port
    if proc.poll() is None:
        proc.kill()
        proc.wait()


def test_serves_the_page_and_nothing_else(served):
    proc, url, port = served
    assert url == f"http://127.0.0.1:{port}/" and port > 0
    status, body = request(port, "/")
    assert status == 200 and b'id="glshade-data"' in body and b"glshadeView" in body
    assert request(port, "/index.html") == (200, body)
    assert request(port, "/", "HEAD") == (200, b"")
    assert request(port, "/?x=1")[0] == 200
    for path in ("/view.js", "/assets/view.js", "/page.html", "/etc/passwd", "/favicon.ico",
                 "/index.html/", "/glshade/view/assets/page.html", "/index.htm"):
        assert request(port, path)[0] == 404, path
    for path in ("/../", "/../etc/passwd", "/..", "/%2e%2e/etc/passwd", "/a/../index.html",
                 "/..%2f..%2fetc%2fpasswd", "/..\\..\\etc\\passwd"):
        assert request(port, path)[0] == 403, path
    assert request(port, "/", host="evil.example:80")[0] == 403   # DNS rebinding
    assert request(port, "/", "POST")[0] == 405
    assert proc.poll() is None


def test_listens_on_loopback_only(served):
    _, _, port = served
    addrs = {a[4][0] for a in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET)}
    for addr in addrs - {"127.0.0.1"}:
        with pytest.raises(OSError):
            socket.create_connection((addr, port), timeout=2).close()


def test_served_page_renders_in_chromium(served, browser, default_scene):
    """The default page (the scene file's 512x320) and its readouts = glshade's own diff."""
    _, url, _ = served
    pg = vh.Page(browser, url)
    try:
        assert pg.requests == [url] and not pg.errors() and pg.blocked == []
        assert pg.js("glshadeView.info.size") == [512, 320]
        r = pg.js("glshadeView.readouts()")
    finally:
        pg.close()
    with gs.Renderer(size=(512, 320)) as gl:
        d = gs.diff(gl.render(default_scene, shading="gouraud"),
                    gl.render(default_scene, shading="phong"), srgb=True)   # the page's default
    both = d.mask_a & d.mask_b
    assert (r["max_levels"], r["over1"]) == (int(d.error[both].max()),
                                             int((d.error[both] > 1).sum()))
    print(f"\n512x320: max |G-P| {r['max_levels']}, {r['over1_percent']:.2f} % > 1 level, "
          f"frame {r['frame_ms']:.1f} ms (GL {r['gl_ms']:.1f} ms)")


def listen_on(port):
    """Listen on 127.0.0.1:port (SO_REUSEADDR: closed connections in TIME_WAIT do not
    count, a listening socket does); OSError while another socket listens there."""
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind(("127.0.0.1", port))
        s.listen()


def test_ctrl_c_stops_cleanly_and_releases_the_port(served):
    proc, _, port = served
    with pytest.raises(OSError):     # negative control: the server holds the port
        listen_on(port)
    t = time.perf_counter()
    rc, out, err = stop(proc)
    print(f"\nstopped {time.perf_counter() - t:.2f} s after SIGINT")
    assert rc == 0 and "stopped" in out and err == "", (rc, out, err)
    listen_on(port)


def test_opens_the_browser_and_takes_a_given_port(tmp_path):
    """Without --no-browser the URL goes to the user's browser ($BROWSER here)."""
    opened = tmp_path / "opened.txt"
    fake = tmp_path / "fake-browser"
    fake.write_text(f'#!/bin/sh\necho "$1" > {opened}\n')
    fake.chmod(0o755)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc, url, got = start("--port", str(port), env={"BROWSER": str(fake)})
    try:
        assert got == port
        deadline = time.monotonic() + 20
        while not opened.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert opened.read_text().strip() == url
    finally:
        assert stop(proc)[0] == 0


def test_port_in_use_is_a_usage_error(capsys):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert main(["view", "--no-browser", "--port", str(port)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"glshade: error: --port: cannot listen on 127.0.0.1:{port}") and \
        "\n" not in err, err


def test_export_writes_one_file_atomically(tmp_path, capsys):
    out = tmp_path / "view.html"
    assert main(["view", str(ASSETS / "materials.toml"), "--export", str(out),
                 "--size", "200x120"]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {out} (")
    text = out.read_text(encoding="utf-8")
    assert '"size":[200,120]' in text and text.rstrip().endswith("</html>")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.html"]   # no temp file left


def test_export_of_a_mesh_file_and_the_default(tmp_path):
    k = tmp_path / "new" / "k.html"                       # its folder is created
    assert main(["view", str(ASSETS / "knot.obj"), "--export", str(k)]) == 0
    assert main(["view", "--export", str(tmp_path / "d.html")]) == 0
    assert "knot" in k.read_text(encoding="utf-8")[:2000]
    assert '"size":[512,320]' in (tmp_path / "d.html").read_text(encoding="utf-8")


@pytest.mark.parametrize("argv, message", [
    (["--export", "{tmp}/v.png"], "--export: {tmp}/v.png: unsupported extension '.png'; "
                                  "use .html or .htm"),
    (["--export", "/dev/null/v.html"], "--export: /dev/null/v.html: cannot create folder "
                                       "/dev/null (File exists)"),   # missing folders are made
    (["{tmp}/missing.obj", "--export", "{tmp}/v.html"], "{tmp}/missing.obj: no such mesh file"),
    (["{tmp}/s.html", "--export", "{tmp}/s.html"], "--export: {tmp}/s.html: is an input of "
                                                   "this command; glshade never overwrites its "
                                                   "inputs, choose another name"),
    (["--port", "70000"], "--port: expected 0..65535 (0: a free port), got 70000"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, argv, message):
    argv = [a.format(tmp=tmp_path) for a in argv]
    assert main(["view", "--no-browser", *argv]) == 2
    err = capsys.readouterr().err
    assert err == f"glshade: error: {message.format(tmp=tmp_path)}\n"
    assert list(tmp_path.iterdir()) == []
