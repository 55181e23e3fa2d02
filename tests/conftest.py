"""Shared fixtures.  Derived data (meshes, maps) goes to a per-session cache
so tests never depend on what a previous run left behind."""

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED = REPO_ROOT.parent / "shared"

os.environ.setdefault("HF_HUB_OFFLINE", "1")


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory):
    if "ACDC_CACHE_DIR" not in os.environ:
        os.environ["ACDC_CACHE_DIR"] = str(tmp_path_factory.mktemp("acdc_cache"))
    yield


@pytest.fixture(autouse=True)
def _fresh_interrupt_state(monkeypatch):
    """Each test starts with no signal recorded and leaves the signal
    handlers as it found them: `acdc_drake.cli.main` installs handlers that
    record a SIGINT for the rest of the process, so a test that interrupts
    on purpose would stop every command-line test after it."""
    import signal

    from acdc_drake.core import errors

    monkeypatch.setattr(errors, "_signals_received", [])
    saved = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    yield
    for s, handler in saved.items():
        signal.signal(s, handler)


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    if not SHARED.is_dir():
        pytest.skip(f"shared data folder {SHARED} is absent")
    return SHARED


class ChatStub:
    """A local OpenAI-compatible chat endpoint for the chat-client tests.

    `answers` holds (HTTP status, message content) pairs served in order
    (then 200 "no more answers"); `requests` records (path, Authorization
    header, JSON body) of every POST."""

    def __init__(self):
        import threading
        from http.server import BaseHTTPRequestHandler, HTTPServer

        stub = self
        self.answers: list[tuple[int, str]] = []
        self.requests: list[tuple[str, str | None, dict]] = []

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                import json

                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                stub.requests.append((self.path, self.headers.get("Authorization"), body))
                status, content = stub.answers.pop(0) if stub.answers else (200, "no more answers")
                payload = json.dumps({"choices": [{"message": {"role": "assistant", "content": content}}]}).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                self.wfile.write(payload)

            def log_message(self, *args):
                pass

        self._server = HTTPServer(("127.0.0.1", 0), Handler)
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)
        self._thread.start()
        self.url = f"http://127.0.0.1:{self._server.server_address[1]}/v1"

    def close(self):
        self._server.shutdown()
        self._server.server_close()
        self._thread.join()


@pytest.fixture
def chat_stub():
    stub = ChatStub()
    yield stub
    stub.close()


@pytest.fixture(scope="session")
def two_room_voxel_map():
    """A hand-made traversability map: two 4 x 4 m rooms side by side along
    x (x 0.5-4.5 and 5.5-9.5 m), split by a 1 m wall with a 1 m doorway
    2 m high; the floor slab fills the lowest voxel layer, the ceiling is
    at 3 m."""
    import numpy as np
    from scipy import ndimage

    from acdc_drake.scene.traversability import TraversabilityMap

    occ = np.ones((100, 50, 32), bool)
    occ[5:45, 5:45, 1:30] = False
    occ[55:95, 5:45, 1:30] = False
    occ[45:55, 20:30, 1:21] = False  # doorway below its lintel
    dist = (ndimage.distance_transform_edt(~occ) * 0.1).astype(np.float32)
    return TraversabilityMap(origin=np.zeros(3), resolution=0.1, occupied=occ, distance_m=dist)
