"""The batch tests' one 2-worker LocalCluster (module-wide)."""

import logging

import pytest


@pytest.fixture(scope="module")
def two_workers():
    """A LocalCluster of 2 single-thread worker processes and its client (module-wide)."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.CRITICAL,
    )  # fmt: skip
    with cluster, Client(cluster) as client:
        yield client
