"""Fixtures shared by the test modules."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def client():
    """A Dask LocalCluster of 2 worker processes (one thread each), and its client."""
    distributed = pytest.importorskip(
        "dask.distributed", reason="the sweep extra (pip install .[sweep]) is not installed"
    )
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()
