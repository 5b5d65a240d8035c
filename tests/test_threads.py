"""lightmodel.threads: the kept pool, its failures, and a forked child's own pool."""

from __future__ import annotations

import multiprocessing
import threading

import numpy as np
import pytest

import lightmodel as lm
from lightmodel import threads


def test_count_follows_the_environment(monkeypatch):
    monkeypatch.setenv("LIGHTMODEL_THREADS", "3")
    assert threads.count() == 3
    monkeypatch.delenv("LIGHTMODEL_THREADS")
    assert 1 <= threads.count() <= threads.MAX_DEFAULT


def test_items_run_on_pool_threads_and_the_pool_is_kept():
    names: list[str] = []
    barrier = threading.Barrier(2, timeout=10)  # both items at once: two threads, or this times out

    def work(_: int) -> None:
        barrier.wait()
        names.append(threading.current_thread().name)

    threads.run(work, range(2), threads=2)
    first = set(names)
    names.clear()
    threads.run(work, range(2), threads=2)
    assert all(n.startswith("lightmodel") for n in names)
    assert set(names) == first  # the same threads: no pool started per call


def test_one_thread_or_one_item_runs_in_the_caller():
    seen: list[str] = []
    threads.run(lambda _: seen.append(threading.current_thread().name), range(3), threads=1)
    threads.run(lambda _: seen.append(threading.current_thread().name), range(1), threads=4)
    assert set(seen) == {threading.current_thread().name}


def test_a_failure_is_raised_after_every_item_ran():
    done: list[int] = []

    def work(i: int) -> None:
        if i == 0:
            raise ArithmeticError("item 0")
        done.append(i)

    with pytest.raises(ArithmeticError, match="item 0"):
        threads.run(work, range(6), threads=2)
    assert sorted(done) == [1, 2, 3, 4, 5]


def _child(queue: multiprocessing.Queue) -> None:
    rng = np.random.default_rng(0)
    n = 2 * lm.model.KERNEL_CHUNK
    out = lm.shade(rng.uniform(-1, 1, (n, 3)), rng.normal(size=(n, 3)), lm.Material(), lm.PointLight((1, 2, 3)),
                   eye=(0, 0, 5))
    queue.put(float(out.sum()))


def test_a_forked_child_makes_its_own_pool(monkeypatch):
    monkeypatch.setenv("LIGHTMODEL_THREADS", "2")
    threads.run(lambda _: None, range(2), threads=2)  # the parent's pool exists before the fork
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_child, args=(queue,))
    child.start()
    child.join(120)
    assert child.exitcode == 0, "the child hung or failed on its parent's pool"
    assert np.isfinite(queue.get(timeout=5))
