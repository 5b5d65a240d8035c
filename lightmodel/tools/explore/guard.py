"""Who may talk to the explorer's server: its own page, nothing else.

Defines
-------
new_secret
    The per-run secret: part of the URL the explorer prints and opens, asked
    of every WebSocket before any state is exchanged (wslink's ``hello``).
allowed_hosts
    The ``Host`` values a request may carry: the address it reached, as
    ``127.0.0.1:PORT`` / ``localhost:PORT`` / ``[::1]:PORT`` (and the
    ``--host`` name when one was given).
refusal
    Why a request is refused (its ``Host`` or, for a WebSocket, its ``Origin``
    is not the served page's), or None.
origin_middleware
    The aiohttp middleware that answers 403 to a refused request, before any
    WebSocket handshake.

A browser lets any page open a WebSocket to ``127.0.0.1``; the ``Origin``
check stops pages from other sites, the ``Host`` check stops a name that a
hostile DNS server points at 127.0.0.1 (DNS rebinding), and the secret stops
everything else that can reach the port.
"""

from __future__ import annotations

import secrets
from collections.abc import Awaitable, Callable, Collection, Mapping
from typing import Any

__all__ = ["new_secret", "allowed_hosts", "refusal", "origin_middleware", "LOOPBACK"]

#: The names of the loopback interface a page may be served under.
LOOPBACK = ("127.0.0.1", "localhost")


def new_secret() -> str:
    """A fresh random secret (256 bits, URL-safe).

    Examples
    --------
    >>> a, b = new_secret(), new_secret()
    >>> a != b and len(a) >= 43
    True
    """
    return secrets.token_urlsafe(32)


def _host_port(host: str, port: int) -> str:
    return f"[{host}]:{port}" if ":" in host else f"{host}:{port}"


def allowed_hosts(local_ip: str, port: int, extra: Collection[str] = ()) -> set[str]:
    """The ``Host`` values of a request that reached ``local_ip:port``.

    Loopback requests may name 127.0.0.1 or localhost; requests that reached
    another interface (only with an explicit ``--host``) may name that
    interface's address or a name in ``extra`` (the ``--host`` the user gave).

    Examples
    --------
    >>> sorted(allowed_hosts("127.0.0.1", 8080))
    ['127.0.0.1:8080', '[::1]:8080', 'localhost:8080']
    >>> sorted(allowed_hosts("192.168.1.5", 8080, extra=["0.0.0.0", "box.lan"]))
    ['192.168.1.5:8080', 'box.lan:8080']
    """
    if local_ip in ("127.0.0.1", "::1", "::ffff:127.0.0.1"):
        return {_host_port(h, port) for h in (*LOOPBACK, "::1")}
    names = {local_ip, *extra} - {"0.0.0.0", "::", ""}
    return {_host_port(h.lower(), port) for h in names}


def refusal(headers: Mapping[str, str], allowed: Collection[str], *, websocket: bool) -> str | None:
    """Why a request with ``headers`` is refused, or None when it comes from the served page.

    Examples
    --------
    >>> ok = {"127.0.0.1:8080", "localhost:8080"}
    >>> refusal({"Host": "127.0.0.1:8080", "Origin": "http://127.0.0.1:8080"}, ok, websocket=True) is None
    True
    >>> refusal({"Host": "127.0.0.1:8080", "Origin": "http://evil.example"}, ok, websocket=True)
    "Origin 'http://evil.example' is not this page's"
    >>> refusal({"Host": "evil.example:8080"}, ok, websocket=False)
    "Host 'evil.example:8080' is not this server's"
    """
    host = headers.get("Host")
    if host is None or host.lower() not in allowed:
        return f"Host {_short(host)} is not this server's"
    origin = headers.get("Origin")
    origins = {f"http://{h}" for h in allowed} | {f"https://{h}" for h in allowed}
    if origin is None and websocket:
        return "a WebSocket without an Origin"
    if origin is not None and origin.lower() not in origins:
        return f"Origin {_short(origin)} is not this page's"
    return None


def _short(value: str | None) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def origin_middleware(extra_hosts: Collection[str] = (),
                      on_refused: Callable[[str], None] | None = None) -> Callable[..., Awaitable[Any]]:
    """An aiohttp middleware: 403 for any request :func:`refusal` refuses, before its handler runs.

    ``extra_hosts``: the ``--host`` name, when the user gave one.
    ``on_refused(reason)``: told of each refusal (the explorer prints one line).
    """
    from aiohttp import web

    @web.middleware
    async def guard(request: web.Request, handler: Callable[[web.Request], Awaitable[web.StreamResponse]]
                    ) -> web.StreamResponse:
        sockname = request.transport.get_extra_info("sockname") if request.transport is not None else None
        if not sockname:
            return web.Response(status=403, text="forbidden\n")
        allowed = allowed_hosts(str(sockname[0]), int(sockname[1]), extra_hosts)
        websocket = request.headers.get("Upgrade", "").lower() == "websocket"
        reason = refusal(request.headers, allowed, websocket=websocket)
        if reason is not None:
            if on_refused is not None:
                on_refused(f"{'WebSocket' if websocket else 'request'} {request.path!r}: {reason}")
            return web.Response(status=403, text="forbidden: lightmodel explore answers only its own page\n")
        return await handler(request)

    return guard
