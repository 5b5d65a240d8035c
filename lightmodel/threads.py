"""The threads :func:`lightmodel.shade` runs its chunks on.

Defines
-------
count
    How many threads to use: ``LIGHTMODEL_THREADS``, or the usable cores (at most 4).
run
    Call a function on each item, on that many threads, and wait for all of them.

The pool is made once per process and thread count and kept: starting threads
costs milliseconds on a small virtual machine, as much as lighting a million
points diffusely, so a fresh pool per call would undo what the threads buy.
A forked child drops its parent's pool (its threads do not exist there) and
makes its own on first use. Work runs on the pool only when it holds more than
one item and more than one thread is asked for; otherwise it runs in the
calling thread.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable
from concurrent.futures import ThreadPoolExecutor, wait
from typing import TypeVar

__all__ = ["count", "run"]

#: The most threads used by default (more gives little for a memory-bound model).
MAX_DEFAULT = 4

_T = TypeVar("_T")
_LOCK = threading.Lock()
_POOLS: dict[int, ThreadPoolExecutor] = {}


def count() -> int:
    """Threads for :func:`lightmodel.shade`: ``LIGHTMODEL_THREADS``, default the usable cores (at most 4).

    Raises
    ------
    ValueError
        When ``LIGHTMODEL_THREADS`` is set but is not a positive whole number.

    Examples
    --------
    >>> import os
    >>> os.environ["LIGHTMODEL_THREADS"] = "2"
    >>> count()
    2
    >>> del os.environ["LIGHTMODEL_THREADS"]
    """
    env = os.environ.get("LIGHTMODEL_THREADS", "").strip()
    if env:
        try:
            n = int(env)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(
                f"LIGHTMODEL_THREADS must be a positive whole number of threads for lightmodel.shade, got {env!r}"
            )
        return n
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(MAX_DEFAULT, cores))


def run(fn: Callable[[_T], object], items: Iterable[_T], threads: int) -> None:
    """``fn(item)`` for every item, on up to ``threads`` threads; returns when all are done.

    An exception in any call is raised here, after the calls already started
    have finished.

    Examples
    --------
    >>> seen = []
    >>> run(seen.append, range(4), threads=2)
    >>> sorted(seen)
    [0, 1, 2, 3]
    """
    work = list(items)
    if threads <= 1 or len(work) <= 1:
        for item in work:
            fn(item)
        return
    pool = _pool(min(threads, len(work)))
    futures = [pool.submit(fn, item) for item in work]
    wait(futures)
    for f in futures:
        f.result()  # the first failure, raised


def _pool(n: int) -> ThreadPoolExecutor:
    with _LOCK:
        pool = _POOLS.get(n)
        if pool is None:
            pool = _POOLS[n] = ThreadPoolExecutor(n, thread_name_prefix="lightmodel")
        return pool


def _forget_pools() -> None:
    """In a forked child: the parent's pools have no threads here; make new ones on demand."""
    global _LOCK
    _POOLS.clear()
    _LOCK = threading.Lock()


os.register_at_fork(after_in_child=_forget_pools)
