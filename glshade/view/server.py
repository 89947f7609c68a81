"""The local server of `glshade view`: 127.0.0.1 only, one page, nothing else.

It serves the page (already built, held in memory) at ``/`` and ``/index.html`` for GET and
HEAD.  Every other path is 404, a path with a ``..`` segment (raw or %-encoded) or a Host
header that is not this server's (DNS rebinding) is 403, any other method 405.  It never
touches the file system after start-up.  Ctrl-C (SIGINT) or SIGTERM stops it: the socket is
closed and :func:`serve` returns normally.
"""
from __future__ import annotations

import signal
import sys
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import unquote

HOST = "127.0.0.1"
PAGE_PATHS = ("/", "/index.html")


class PageHandler(BaseHTTPRequestHandler):
    """Serves ``server.page`` (bytes) and refuses everything else."""

    server: PageServer

    server_version = "glshade-view"
    sys_version = ""

    def do_GET(self):
        self._answer(body=True)

    def do_HEAD(self):
        self._answer(body=False)

    def _refuse_method(self):
        self._send(HTTPStatus.METHOD_NOT_ALLOWED, b"method not allowed\n", True,
                   {"Allow": "GET, HEAD"})

    do_POST = do_PUT = do_DELETE = do_PATCH = do_OPTIONS = _refuse_method

    def _answer(self, body: bool):
        status = self.status_for(self.path, self.headers.get("Host", ""))
        if status is HTTPStatus.OK:
            self._send(status, self.server.page, body, {"Content-Type": "text/html; charset=utf-8"})
        else:
            self._send(status, f"{status.value} {status.phrase}\n".encode(), body, {})

    def status_for(self, path: str, host: str) -> HTTPStatus:
        """OK for the page; FORBIDDEN for ``..`` segments or a foreign Host; else NOT_FOUND."""
        if host not in self.server.hosts:
            return HTTPStatus.FORBIDDEN
        target = path.split("?", 1)[0].split("#", 1)[0]
        if ".." in unquote(target).replace("\\", "/").split("/"):
            return HTTPStatus.FORBIDDEN
        return HTTPStatus.OK if target in PAGE_PATHS else HTTPStatus.NOT_FOUND

    def _send(self, status, payload: bytes, body: bool, headers: dict):
        self.send_response(status)
        for k, v in {"Content-Length": str(len(payload)), "Cache-Control": "no-store",
                     "X-Content-Type-Options": "nosniff", **headers}.items():
            self.send_header(k, v)
        self.end_headers()
        if body:
            self.wfile.write(payload)

    def log_message(self, format, *args):   # quiet: the command prints the URL, nothing else
        pass


class PageServer(ThreadingHTTPServer):
    """A ThreadingHTTPServer on 127.0.0.1 holding one page."""

    daemon_threads = True
    allow_reuse_address = True    # a restart on the same --port right after Ctrl-C works

    def __init__(self, page: bytes, port: int = 0):
        super().__init__((HOST, port), PageHandler)
        self.page = page
        port = self.server_address[1]
        self.hosts = {f"{HOST}:{port}", f"localhost:{port}"}

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.server_address[1]}/"


def serve(server: PageServer, ready=None) -> None:
    """Serve until SIGINT / SIGTERM, then close the socket.  ``ready()`` runs once serving."""
    stop = threading.Event()

    def on_signal(signum, frame):
        stop.set()

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.2},
                              name="glshade-view-server", daemon=True)
    try:
        thread.start()
        if ready is not None:
            ready()
        while not stop.wait(0.5):
            pass
    finally:
        server.shutdown()
        thread.join()
        server.server_close()
        for s, handler in old.items():
            signal.signal(s, handler)
        sys.stdout.flush()
