"""cli.cluster: the one Dask client of the commands (SPEC section 12)."""
from __future__ import annotations

import pytest

pytest.importorskip("distributed")

from cli.cluster import ClusterError, client, map_ordered  # noqa: E402
from cli.errors import CliError  # noqa: E402


def test_local_cluster_returns_results_in_the_items_order():
    with client(None, workers=2) as dask_client:
        assert map_ordered(dask_client, pow, [3, 2, 5], exp=2) == [9, 4, 25]


def test_an_unreachable_scheduler_is_one_line_and_exit_status_2():
    with pytest.raises(ClusterError) as info:
        with client("tcp://127.0.0.1:1", timeout=1):
            pass
    message = str(info.value)
    assert isinstance(info.value, CliError) and info.value.exit_status == 2
    assert "\n" not in message and "tcp://127.0.0.1:1" in message and "scheduler" in message


def test_an_address_without_a_port_is_refused_before_connecting():
    with pytest.raises(ClusterError, match="expected tcp://HOST:PORT"):
        with client("localhost"):
            pass


def _fails(item: int) -> int:
    raise CliError(f"item {item} is bad")


def test_a_task_error_comes_back_as_the_same_one_line_error():
    with client(None, workers=1) as dask_client:
        with pytest.raises(CliError, match="item 7 is bad"):
            map_ordered(dask_client, _fails, [7])
