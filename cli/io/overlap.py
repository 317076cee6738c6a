"""Reading, deciding and writing a log at the same time, on threads (SPEC section 12).

pyarrow reads and writes without the GIL and the batch kernel releases it too, so a log's
blocks go through three stages at once: :func:`prefetch` reads the next blocks on a thread
while the caller decides the current one, and :class:`Background` writes the answered
blocks on another thread, in order. The queues between them hold a few blocks, so memory
stays bounded by the block size. An error in a thread is raised again in the caller (at
its next step, as if it had happened there), and when the caller stops early both
threads stop too.

>>> out = []
>>> with Background(out.append) as sink:
...     for item in prefetch(iter(range(5))):
...         sink.put(item * 10)
>>> out
[0, 10, 20, 30, 40]
"""
from __future__ import annotations

import queue
import threading
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

__all__ = ["DEPTH", "prefetch", "Background"]

#: Blocks a queue holds between two stages.
DEPTH = 2
_POLL = 0.05  # seconds between looks at the stop flag of a thread blocked on a full queue

T = TypeVar("T")
_END = object()


class _Failure:
    """An exception of a thread, carried to the caller."""

    def __init__(self, error: BaseException) -> None:
        self.error = error


def _put(into: queue.Queue, item: Any, stop: threading.Event) -> bool:
    """Put ``item`` when there is room; False when ``stop`` is set first."""
    while not stop.is_set():
        try:
            into.put(item, timeout=_POLL)
            return True
        except queue.Full:
            continue
    return False


def prefetch(items: Iterator[T], depth: int = DEPTH) -> Iterator[T]:
    """The items of ``items`` in order, made on a background thread up to ``depth`` ahead.

    An exception of ``items`` is raised here, where its item would have come; closing this
    generator early (or an error in the caller) stops the thread after the item it is
    making."""
    ready: queue.Queue = queue.Queue(depth)
    stop = threading.Event()

    def produce() -> None:
        try:
            for item in items:
                if not _put(ready, item, stop):
                    return
            _put(ready, _END, stop)
        except BaseException as exc:  # carried to the caller, raised there
            _put(ready, _Failure(exc), stop)
        finally:
            close = getattr(items, "close", None)
            if close is not None:
                close()

    thread = threading.Thread(target=produce, name="dsmt-grasp-read", daemon=True)
    thread.start()
    try:
        while True:
            item = ready.get()
            if item is _END:
                return
            if isinstance(item, _Failure):
                raise item.error
            yield item
    finally:
        stop.set()
        thread.join()


class Background:
    """``write(item)`` for each item :meth:`put`, in order, on a background thread.

    Use it as a context manager: leaving the block normally waits for the last write (and
    raises its error); leaving it by an exception stops the thread without the writes still
    queued. An error of ``write`` is raised at the next :meth:`put` or at the end."""

    def __init__(self, write: Callable[[Any], None], depth: int = DEPTH) -> None:
        self._write = write
        self._queue: queue.Queue = queue.Queue(depth)
        self._stop = threading.Event()
        self._failure: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="dsmt-grasp-write", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while True:
            item = self._queue.get()
            if item is _END or self._stop.is_set():
                return
            try:
                self._write(item)
            except BaseException as exc:  # raised in the caller
                self._failure = exc
                self._stop.set()
                return

    def put(self, item: Any) -> None:
        """Queue ``item`` for writing (waits while the queue is full)."""
        self._raise()
        if not _put(self._queue, item, self._stop):
            self._raise()

    def _raise(self) -> None:
        if self._failure is not None:
            raise self._failure

    def close(self) -> None:
        """Wait for every queued write; raise the error of one that failed."""
        _put(self._queue, _END, self._stop)
        self._thread.join()
        self._raise()

    def abort(self) -> None:
        """Stop without the writes still queued."""
        self._stop.set()
        try:
            self._queue.put_nowait(_END)  # wakes a thread waiting for work
        except queue.Full:
            pass  # the thread is writing: it sees the stop flag at its next item
        self._thread.join()

    def __enter__(self) -> "Background":
        return self

    def __exit__(self, kind: Any, value: Any, tb: Any) -> None:
        if kind is None:
            self.close()
        else:
            self.abort()
