"""Dask for the commands that fan out (SPEC section 12): ``decide --dask``, ``study``, ``calibrate``.

:func:`client` is the one place a Dask client is made: a local cluster in this process when
no address is given (threads, so nothing is pickled and start-up stays under a second), or
the scheduler of a real cluster at ``ADDRESS`` (``tcp://host:8786``). An unreachable
scheduler, or Dask not installed, is one line and exit status 2 (:class:`ClusterError`).
:func:`map_ordered` runs a function over items on the cluster and returns the results in
the items' order, so the output of a run does not depend on which worker was fastest.

>>> with client(None, workers=1) as dask_client:
...     map_ordered(dask_client, abs, [-2, 3, -1])
[2, 3, 1]
"""
from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from cli.errors import CliError

__all__ = ["ClusterError", "EXTRA_HINT", "CONNECT_TIMEOUT_S", "client", "map_ordered"]

#: What to install when Dask is missing.
EXTRA_HINT = "pip install 'dsmt-grasp[dask]'"
#: How long to wait for a scheduler before giving up (seconds).
CONNECT_TIMEOUT_S = 10


class ClusterError(CliError, RuntimeError):
    """Dask is not installed, or the scheduler cannot be reached (exit status 2)."""


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise ClusterError(f"--dask needs Dask's distributed scheduler; install the extra: "
                           f"{EXTRA_HINT}") from None
    return distributed


@contextlib.contextmanager
def client(address: str | None = None, workers: int | None = None,
           processes: bool = False, timeout: float = CONNECT_TIMEOUT_S) -> Iterator[Any]:
    """A ``distributed.Client``: on a local cluster (``address`` None) or on the scheduler at
    ``address``; closed (and the local cluster shut down) when the block ends.

    ``workers`` is the local cluster's worker count (default: this machine's cores, at most
    4) and ``processes`` whether they are processes (default threads: the batch kernels
    release the GIL). Raises :class:`ClusterError` when the scheduler does not answer within
    ``timeout`` seconds.
    """
    distributed = _distributed()
    import logging

    with contextlib.ExitStack() as stack:
        if address is None:
            count = workers or max(1, min(4, os.cpu_count() or 1))
            try:
                cluster = stack.enter_context(distributed.LocalCluster(
                    n_workers=count, threads_per_worker=1, processes=processes,
                    dashboard_address=None, silence_logs=logging.ERROR))
            except (OSError, RuntimeError) as exc:
                raise ClusterError(f"--dask: cannot start a local Dask cluster: "
                                   f"{_one_line(exc)}") from None
            dask_client = stack.enter_context(distributed.Client(cluster))
        else:
            if "://" not in address and ":" not in address:
                raise ClusterError(f"--dask {address}: not a scheduler address; expected "
                                   "tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786)")
            try:
                dask_client = stack.enter_context(
                    distributed.Client(address, timeout=f"{timeout}s"))
            except (OSError, TimeoutError, ValueError) as exc:
                raise ClusterError(f"--dask {address}: cannot reach the Dask scheduler "
                                   f"({_one_line(exc)}); expected a running scheduler, "
                                   "e.g. started with 'dask scheduler'") from None
        yield dask_client


def map_ordered(dask_client: Any, function: Callable[..., Any], items: Iterable[Any],
                **kwargs: Any) -> list[Any]:
    """``[function(item, **kwargs) for item in items]`` computed on the cluster, in order.

    The first task that raises re-raises its exception here (a :class:`CliError` from a
    worker stays one line); ``pure=False`` so equal items still run once each.
    """
    futures = [dask_client.submit(function, item, pure=False, **kwargs) for item in items]
    try:
        return dask_client.gather(futures)
    finally:
        for future in futures:
            future.release()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())[:200] or type(exc).__name__
