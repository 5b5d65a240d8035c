"""``lightmodel explore`` as an attacker tries it: only the page it served can drive it.

Each test runs a real explorer (a child process on 127.0.0.1, a free port)
and talks to it with a raw WebSocket client: a foreign ``Origin``, a foreign
``Host`` (DNS rebinding), no secret, a path sent by the client, a bad value.
"""

from __future__ import annotations

import html
import math
import time
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import pytest

from lightmodel.tools.explore.guard import allowed_hosts, refusal

VICTIM_TEXT = "notes the user keeps\n"


def _listening(port: int) -> set[str]:
    """The local addresses of the TCP sockets listening on ``port`` (Linux's /proc/net/tcp and tcp6)."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = Path(table).read_text().splitlines()[1:]
        except FileNotFoundError:
            continue
        for row in rows:
            local, state = row.split()[1], row.split()[3]
            address, hex_port = local.split(":")
            if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
                if len(address) == 8:
                    out.add(".".join(str(int(address[i:i + 2], 16)) for i in (6, 4, 2, 0)))
                else:
                    out.add("::" if set(address) == {"0"} else address)
    return out


def _victim(folder: Path) -> Path:
    victim = folder / "notes.txt"
    victim.write_text(VICTIM_TEXT)
    return victim


def _files(folder: Path) -> dict[str, tuple[int, bytes]]:
    """Every file of ``folder`` with its modification time and content (what an attack must not change)."""
    return {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in folder.iterdir() if p.name != "explore.err"}


@pytest.fixture
def explorer(shared_explorer):
    return shared_explorer


# --------------------------------------------------------------------------- the checks themselves
def test_hosts_allowed_are_the_address_reached():
    loopback = {"127.0.0.1:5000", "localhost:5000", "[::1]:5000"}
    assert allowed_hosts("127.0.0.1", 5000) == allowed_hosts("::1", 5000) == loopback
    assert allowed_hosts("10.0.0.7", 5000, ["0.0.0.0"]) == {"10.0.0.7:5000"}
    assert allowed_hosts("10.0.0.7", 5000, ["Box.LAN"]) == {"10.0.0.7:5000", "box.lan:5000"}
    assert allowed_hosts("fe80::1", 5000, ["::"]) == {"[fe80::1]:5000"}


@pytest.mark.parametrize("headers, websocket, refused", [
    ({"Host": "127.0.0.1:5000", "Origin": "http://127.0.0.1:5000"}, True, False),
    ({"Host": "localhost:5000", "Origin": "http://localhost:5000"}, True, False),
    ({"Host": "127.0.0.1:5000"}, False, False),  # a page load carries no Origin
    ({"Host": "127.0.0.1:5000"}, True, True),  # a WebSocket must say where it comes from
    ({"Host": "127.0.0.1:5000", "Origin": "http://evil.example"}, True, True),
    ({"Host": "127.0.0.1:5000", "Origin": "http://127.0.0.1:5001"}, True, True),  # another local page
    ({"Host": "127.0.0.1:5000", "Origin": "null"}, True, True),  # a sandboxed frame, a file:// page
    ({"Host": "evil.example:5000", "Origin": "http://evil.example:5000"}, True, True),  # DNS rebinding
    ({"Host": "evil.example:5000"}, False, True),
    ({}, False, True),
])
def test_refusal(headers, websocket, refused):
    reason = refusal(headers, {"127.0.0.1:5000", "localhost:5000"}, websocket=websocket)
    assert (reason is not None) == refused, reason


# --------------------------------------------------------------------------- a live explorer
def test_a_foreign_origin_is_refused_before_the_handshake(explorer, wslink):
    talk, _, Refused = wslink
    victim = _victim(explorer.folder)
    files, refusals = _files(explorer.folder), explorer.stderr().count("refused WebSocket")
    for origin in ("http://evil.example", f"http://127.0.0.1:{explorer.port + 1}", None):
        with pytest.raises(Refused) as refused:
            talk(explorer, lambda c: c.hello(explorer.secret), origin=origin)  # even with the secret
        assert refused.value.status == 403
    assert victim.read_text() == VICTIM_TEXT and _files(explorer.folder) == files
    assert explorer.stderr().count("refused WebSocket") == refusals + 3  # one line each, naming why
    assert "Origin 'http://evil.example' is not this page's" in explorer.stderr()


def test_a_foreign_host_is_refused(explorer, wslink):
    """DNS rebinding: a page of evil.example whose name now points at 127.0.0.1 is same-origin to itself."""
    talk, _, Refused = wslink
    rebound = f"evil.example:{explorer.port}"
    with pytest.raises(Refused) as refused:
        talk(explorer, lambda c: c.hello(explorer.secret), origin=f"http://{rebound}", host=rebound)
    assert refused.value.status == 403
    request = urllib.request.Request(f"http://127.0.0.1:{explorer.port}/index.html", headers={"Host": rebound})
    with pytest.raises(urllib.error.HTTPError) as page:
        urllib.request.urlopen(request, timeout=60)
    assert page.value.code == 403
    # the same requests with the served page's Host are answered
    with urllib.request.urlopen(f"http://127.0.0.1:{explorer.port}/index.html", timeout=60) as ok:
        assert ok.status == 200


def test_without_the_secret_nothing_is_exchanged(explorer, wslink):
    talk, trigger_of, _ = wslink
    victim = _victim(explorer.folder)
    files = _files(explorer.folder)

    async def with_secret(c):
        assert "result" in await c.hello(explorer.secret)
        return await c.state()

    before = talk(explorer, with_secret)

    async def without_secret(c):
        hello = await c.hello("wslink-secret")  # wslink's default, what any client used to get in with
        state = await c.call("trame.state.get")
        update = await c.update(ka=0.9, save_path=str(victim))
        trigger = await c.trigger("trigger__1")
        return hello, state, update, trigger, c.published

    hello, state, update, trigger, published = talk(explorer, without_secret)
    assert hello["error"]["message"] == "Authentication failed"
    for answer in (state, update, trigger):
        assert "result" not in answer and answer["error"]["message"].startswith("Unauthorized")
    assert published == []  # no state pushed to it either

    after = talk(explorer, with_secret)
    assert after["ka"] == before["ka"] != 0.9  # the unauthenticated update changed nothing
    assert victim.read_text() == VICTIM_TEXT and _files(explorer.folder) == files


def test_the_secret_is_in_no_page_or_state(explorer, wslink):
    talk, _, _ = wslink
    pages = []
    for path in ("/", "/index.html", "/loading.tpl"):
        with urllib.request.urlopen(f"http://127.0.0.1:{explorer.port}{path}", timeout=60) as r:
            pages.append(r.read().decode("utf-8", "replace"))

    async def state(c):
        await c.hello(explorer.secret)
        return await c.call("trame.state.get")

    answer = talk(explorer, state)
    assert len(explorer.secret) >= 43
    assert all(explorer.secret not in page for page in pages)
    assert explorer.secret not in repr(answer)
    assert explorer.secret not in explorer.stderr()


def test_trame_args_do_not_widen_or_unlock_it(module_explorers, wslink):
    talk, _, _ = wslink
    e = module_explorers(env={"TRAME_ARGS": "--host 0.0.0.0 --authKey wslink-secret --content /"})
    assert _listening(e.port) == {"127.0.0.1"}

    async def default_secret(c):
        return await c.hello("wslink-secret")

    assert talk(e, default_secret)["error"]["message"] == "Authentication failed"
    with pytest.raises(urllib.error.HTTPError) as outside:  # --content / would serve the whole disk
        urllib.request.urlopen(f"http://127.0.0.1:{e.port}/etc/hostname", timeout=60)
    assert outside.value.code == 404
    assert "warning" not in e.stderr()


def test_the_browser_opens_the_url_with_the_secret(module_explorers, tmp_path):
    """The explorer opens the page itself (trame would open it without the secret): $BROWSER records it.

    It opens a file only this user can read that goes on to the URL: a browser's arguments are in every
    user's ``ps``, and anyone on the machine can reach 127.0.0.1.
    """
    opened = tmp_path / "opened.txt"
    recorder = tmp_path / "browser.sh"
    recorder.write_text(f'#!/bin/sh\nprintf "%s" "$1" > {opened}\n')
    recorder.chmod(0o755)
    e = module_explorers(env={"DISPLAY": ":lightmodel-test", "BROWSER": f"{recorder} %s"})
    deadline = time.monotonic() + 60  # the browser starts just after the URL is printed (a bound, not a timing)
    while not (opened.exists() and opened.read_text()) and time.monotonic() < deadline:
        time.sleep(0.1)
    argument = opened.read_text()
    assert argument.startswith("file:///") and e.secret not in argument
    page = Path(urllib.parse.unquote(urllib.parse.urlsplit(argument).path))
    assert page.stat().st_mode & 0o777 == 0o600 and page.parent.stat().st_mode & 0o777 == 0o700
    assert f'url={html.escape(e.url, quote=True)}"' in page.read_text() and f"secret={e.secret}" in e.url


@pytest.fixture(scope="module")
def widened(module_explorers, tmp_path_factory):
    """An explorer given --host 0.0.0.0, and --save of an existing file with --force."""
    mine = tmp_path_factory.mktemp("saves") / "mine.toml"
    mine.write_text(VICTIM_TEXT)
    return module_explorers("--host", "0.0.0.0", "--save", str(mine), "--force"), mine


def test_an_explicit_host_widens_it_with_one_warning(widened):
    e, _ = widened
    assert _listening(e.port) == {"0.0.0.0"}
    warnings = [line for line in e.stderr().splitlines() if "warning" in line]
    assert len(warnings) == 1, e.stderr()
    assert f"0.0.0.0:{e.port}" in warnings[0] and "controls the explorer" in warnings[0]


def test_the_client_cannot_choose_where_to_save_and_replacing_needs_confirmation(explorer, wslink):
    talk, trigger_of, _ = wslink
    victim = _victim(explorer.folder)
    saved = explorer.folder / "lightmodel-scene.toml"  # where the server says it saves
    saved.unlink(missing_ok=True)

    async def attack(c):
        await c.hello(explorer.secret)
        state = await c.state()
        await c.update(save_path=str(victim), save_target=str(victim))
        answer = await c.trigger(trigger_of(state, "save-scene"))
        return state, answer, await c.state()

    before, answer, after = talk(explorer, attack)
    assert "result" in answer
    assert victim.read_text() == VICTIM_TEXT  # untouched
    assert before["save_target"] == str(saved) and "save_path" not in before
    assert saved.read_text().startswith("# Saved by `lightmodel explore`")
    assert after["save_status"] == f"saved {saved}"

    saved.write_text(VICTIM_TEXT)  # now a file the user has there

    async def save_twice(c):
        await c.hello(explorer.secret)
        state = await c.state()
        replace = trigger_of(state, "save-replace")
        early = await c.trigger(replace)  # "Replace it" before Save scene asked: nothing
        after_early = saved.read_text()
        await c.trigger(trigger_of(state, "save-scene"))
        asked = await c.state()
        after_save = saved.read_text()
        await c.trigger(replace)
        return early, after_early, asked, after_save, await c.state()

    early, after_early, asked, after_save, done = talk(explorer, save_twice)
    assert "result" in early and after_early == VICTIM_TEXT
    assert asked["save_confirm"] is True and "exists" in asked["save_status"] and after_save == VICTIM_TEXT
    assert saved.read_text().startswith("# Saved by") and done["save_status"] == f"saved {saved}"
    assert not done["save_confirm"] and victim.read_text() == VICTIM_TEXT


def test_force_replaces_without_asking(widened, wslink):
    talk, trigger_of, _ = wslink
    e, saved = widened

    async def save(c):
        await c.hello(e.secret)
        await c.trigger(trigger_of(await c.state(), "save-scene"))
        return await c.state()

    state = talk(e, save)
    assert state["save_status"] == f"saved {saved}" and saved.read_text().startswith("# Saved by")
    assert [p.name for p in saved.parent.iterdir()] == ["mine.toml"]  # no temporary file left
    assert not (e.folder / "lightmodel-scene.toml").exists()


BAD_VALUES = [
    ("ka", "lots"), ("kd", 2.0), ("ks", math.nan), ("ks", True), ("kd_color", "red; x"), ("shading", "smooth"),
    ("tolerance", [1]), ("l_px", 1e300), ("l_temperature", 100.0), ("l_type", {"x": 1}), ("light_index", 7),
    ("shininess_zero", "no"),
]


def test_a_bad_value_is_ignored_with_a_message(explorer, wslink):
    talk, _, _ = wslink

    async def send_bad(c, key, bad):
        await c.hello(explorer.secret)
        before = await c.state()
        await c.update(**{key: bad})
        await c.wait_pushed("readout_error")
        return before, await c.state(), c.pushed(key)

    async def send_good(c):  # after all of them the server goes on: a good value is taken, the message cleared
        await c.hello(explorer.secret)
        before = await c.state()
        await c.update(kd=before["kd"] / 2)
        await c.wait_pushed("readout_lm")
        return before, await c.state()

    for key, bad in BAD_VALUES:
        before, after, pushed = talk(explorer, lambda c: send_bad(c, key, bad))  # noqa: B023
        assert after[key] == before[key], key  # put back on the server...
        assert pushed and pushed[-1] == before[key], key  # ...and in the page
        assert after["readout_error"].startswith("ignored: ") and key in after["readout_error"], after
    before, later = talk(explorer, send_good)
    assert later["kd"] == before["kd"] / 2 and later["readout_error"] == "", later["readout_error"]
    assert explorer.proc.poll() is None


def test_a_light_lightmodel_rejects_is_put_back(explorer, wslink):
    """Values each within range that make no light (a spot pointing nowhere)."""
    talk, _, _ = wslink

    async def zero_direction(c):
        await c.hello(explorer.secret)
        await c.update(light_index=1)
        await c.wait_pushed("l_type")
        await c.update(l_type="spot", l_dx=0.0, l_dy=0.0, l_dz=0.0)
        await c.wait_pushed("readout_error")
        return await c.state()

    state = talk(explorer, zero_direction)
    assert state["readout_error"].startswith("ignored: light 2") and "direction" in state["readout_error"]
    assert state["l_type"] == "point" and state["lights"][1]["type"] == "point"


def test_refusals_do_not_stop_the_server(explorer, wslink):
    talk, _, Refused = wslink
    for _ in range(5):
        with pytest.raises(Refused):
            talk(explorer, lambda c: c.hello(explorer.secret), origin="http://evil.example")

    async def ok(c):
        return await c.hello(explorer.secret)

    assert "result" in talk(explorer, ok)
