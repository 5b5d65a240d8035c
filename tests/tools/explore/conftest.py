"""A running ``lightmodel explore`` (a child process on 127.0.0.1, a free port) and a raw wslink client.

The client speaks wslink's protocol over aiohttp's WebSocket client, with
whatever ``Origin``, ``Host`` and secret a test gives: what any program (or
a foreign page, through the browser) could send.
"""

from __future__ import annotations

import asyncio
import os
import re
import selectors
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

import pytest

from tests.support.render import require_gl

SCENE = """
shading = "phong"
window_size = [320, 280]
background = "black"

[mesh]
example = "sphere"
options = { theta_resolution = 10, phi_resolution = 10 }
smooth_shading = true

[material]
ambient = 0.1
diffuse = "tab:orange"
specular = 0.9
shininess = 80

[[lights]]
type = "ambient"
ambient = 0.2

[[lights]]
type = "point"
position = [1, -4, 3]

[camera]
position = [0, -4, 2]
focal_point = [0, 0, 0]
view_up = [0, 0, 1]
"""

#: Seconds a server may take to print its URL (a bound, never a measurement).
START_BOUND_S = 180.0


@dataclass
class Explorer:
    """A running explorer: its URL (with the secret), the parts of it, its folder and its output."""

    proc: subprocess.Popen
    url: str
    port: int
    secret: str
    folder: Path
    stdout: list[str] = field(default_factory=list)

    @property
    def origin(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def stderr(self) -> str:
        return (self.folder / "explore.err").read_text()


def start_explorer(folder: Path, *args: str, env: dict[str, str] | None = None) -> Explorer:
    """``lightmodel explore coarse.toml --no-browser ARGS`` started in ``folder``, once it has printed its URL
    (``env`` with a ``DISPLAY``: without ``--no-browser``)."""
    require_gl()
    (folder / "coarse.toml").write_text(SCENE)
    environment = dict(os.environ, VTK_DEFAULT_OPENGL_WINDOW="vtkEGLRenderWindow")
    environment.pop("DISPLAY", None)  # --no-browser is the default without a display
    environment.update(env or {})
    browser = [] if "DISPLAY" in environment else ["--no-browser"]
    err = open(folder / "explore.err", "w")
    proc = subprocess.Popen([sys.executable, "-c", "import sys; from lightmodel.cli import main; "
                             "sys.exit(main(sys.argv[1:]))", "explore", "coarse.toml", *browser, *args],
                            cwd=folder, stdout=subprocess.PIPE, stderr=err, text=True, env=environment)
    err.close()
    lines: list[str] = []
    sel = selectors.DefaultSelector()
    sel.register(proc.stdout, selectors.EVENT_READ)
    deadline = time.monotonic() + START_BOUND_S
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if sel.select(timeout=1.0):
                line = proc.stdout.readline()
                lines.append(line)
                found = re.search(r"(http://127\.0\.0\.1:(\d+)/\?\S+)", line)
                if found:
                    secret = parse_qs(urlsplit(found[1]).query)["secret"][0]
                    return Explorer(proc, found[1], int(found[2]), secret, folder, lines)
    finally:
        sel.close()
    stop(proc)
    raise AssertionError(f"no URL from lightmodel explore: {''.join(lines)}{(folder / 'explore.err').read_text()}")


def stop(*procs: subprocess.Popen) -> None:
    """Stop the explorers: SIGTERM to all, then SIGKILL to any still running after 20 s."""
    for proc in procs:
        proc.terminate()
    for proc in procs:
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(20)


# --------------------------------------------------------------------------- a raw wslink client
class Refused(Exception):
    """The server answered the WebSocket handshake with an HTTP status."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


class WslinkClient:
    """One WebSocket to the explorer, speaking wslink (msgpack, chunked); every wait bounded."""

    def __init__(self, ws):
        from wslink.chunking import UnChunker

        self.ws = ws
        self.unchunker = UnChunker()
        self.unchunker.set_max_message_size(1 << 30)
        self.published: list[dict] = []  # what the server pushed unasked (state changes)
        self.n = 0

    async def call(self, method: str, *args, system: bool = False, timeout_s: float = 60.0) -> dict:
        import aiohttp
        import msgpack
        from wslink.chunking import generate_chunks

        self.n += 1
        rpcid = "system:c0:0" if system else f"rpc:c0:{self.n}"
        message = msgpack.packb({"wslink": "1.0", "id": rpcid, "method": method, "args": list(args), "kwargs": {}})
        for chunk in generate_chunks(message, 1 << 20):
            await self.ws.send_bytes(chunk)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            msg = await asyncio.wait_for(self.ws.receive(), max(deadline - time.monotonic(), 0.1))
            if msg.type != aiohttp.WSMsgType.BINARY:
                return {"closed": msg.type}
            full = self.unchunker.process_chunk(msg.data)
            if full is None:
                continue
            if full.get("id") == rpcid:
                return full
            self.published.append(full)
        raise AssertionError(f"no answer to {method} within {timeout_s} s")

    async def hello(self, secret: str) -> dict:
        return await self.call("wslink.hello", {"secret": secret}, system=True)

    async def state(self) -> dict:
        return (await self.call("trame.state.get"))["result"]["state"]

    async def update(self, **changes) -> dict:
        return await self.call("trame.state.update", [{"key": k, "value": v} for k, v in changes.items()])

    async def trigger(self, name: str) -> dict:
        return await self.call("trame.trigger", name, [], {})

    def pushed(self, key: str) -> list:
        """Values of ``key`` the server pushed so far (trame's state topic)."""
        return [m["result"][key] for m in self.published
                if str(m.get("id", "")).startswith("publish:trame.state.topic")
                and isinstance(m.get("result"), dict) and key in m["result"]]

    async def wait_pushed(self, key: str, timeout_s: float = 60.0) -> list:
        """The values of ``key`` pushed, once there is one (waiting at most ``timeout_s``)."""
        deadline = time.monotonic() + timeout_s
        while not self.pushed(key) and time.monotonic() < deadline:
            try:
                msg = await asyncio.wait_for(self.ws.receive(), max(deadline - time.monotonic(), 0.1))
            except TimeoutError:
                break
            full = self.unchunker.process_chunk(msg.data) if isinstance(msg.data, bytes) else None
            if full is not None:
                self.published.append(full)
        return self.pushed(key)


async def _session(explorer: Explorer, scenario, *, origin: str | None, host: str | None = None):
    import aiohttp

    headers = {}
    if origin is not None:
        headers["Origin"] = origin
    if host is not None:
        headers["Host"] = host
    async with aiohttp.ClientSession(timeout=aiohttp.ClientTimeout(total=300)) as http:
        try:
            ws = await http.ws_connect(f"http://127.0.0.1:{explorer.port}/ws", headers=headers)
        except aiohttp.WSServerHandshakeError as exc:
            raise Refused(exc.status) from None
        try:
            return await scenario(WslinkClient(ws))
        finally:
            await ws.close()


def talk(explorer: Explorer, scenario, *, origin: str | None = "own", host: str | None = None):
    """Run ``await scenario(client)`` on a fresh WebSocket (``origin="own"``: the served page's)."""
    return asyncio.run(_session(explorer, scenario, origin=explorer.origin if origin == "own" else origin,
                                host=host))


def trigger_of(state: dict, element_id: str) -> str:
    """The trigger name of the button with ``element_id`` in the page's template (as a page would read it)."""
    templates = " ".join(v for k, v in state.items() if isinstance(v, str) and "template" in k)
    for tag in re.findall(r"<(?:VBtn|v-btn)\b[^>]*>", templates):
        if f'id="{element_id}"' in tag:
            found = re.search(r"trigger\('([^']+)'\)", tag)
            if found:
                return found[1]
    raise AssertionError(f"no button #{element_id} in the template")


@pytest.fixture
def wslink():
    """(talk, trigger_of, Refused) for tests that drive the explorer as a client would."""
    return talk, trigger_of, Refused


@pytest.fixture(scope="module")
def shared_explorer(tmp_path_factory):
    """One explorer for a whole test module (a server start is the slow part); tests compare before/after."""
    e = start_explorer(tmp_path_factory.mktemp("explore"))
    try:
        yield e
    finally:
        stop(e.proc)


@pytest.fixture(scope="module")
def module_explorers(tmp_path_factory):
    """``start(*args, env=...)``: explorers (each in a fresh folder) kept for a whole module, then stopped."""
    started: list[Explorer] = []

    def start(*args: str, env: dict[str, str] | None = None) -> Explorer:
        e = start_explorer(tmp_path_factory.mktemp("explore"), *args, env=env)
        started.append(e)
        return e

    try:
        yield start
    finally:
        stop(*(e.proc for e in started))
