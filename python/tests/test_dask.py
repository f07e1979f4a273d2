"""The recipe of the README: a sweep's shards spread over a Dask cluster (`Client.map` over
`resilient.sweep(…, shard=(k, n))`, then `resilient.merge`), on a real `LocalCluster` of two worker processes."""

from __future__ import annotations

import numpy as np
import pytest

import resilient
from conftest import SCENARIOS

distributed = pytest.importorskip("distributed")

SWEEP = str(SCENARIOS / "sweeps" / "duration-delay-grid.toml")
SHARDS = 4


def run_shard(k: int) -> resilient.Table:
    # What each worker runs: one shard, on one thread (the cluster provides the parallelism).
    return resilient.sweep(SWEEP, shard=(k, SHARDS), threads=1)


def test_shards_on_a_dask_cluster_merge_into_the_single_process_table():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            futures = client.map(run_shard, range(1, SHARDS + 1))
            shards = client.gather(futures)
            workers = {who for who in client.who_has(futures).values() for who in who}
    assert len(workers) == 2, "each worker process ran shards"
    assert [t.metadata["shard"] for t in shards] == [{"index": k, "count": SHARDS} for k in range(1, SHARDS + 1)]
    merged = resilient.merge(shards)
    single = resilient.sweep(SWEEP)
    assert merged.to_csv() == single.to_csv()
    assert list(merged) == list(single)
    for name in single:
        assert merged[name].dtype == single[name].dtype, name
        assert np.array_equal(merged[name], single[name], equal_nan=single[name].dtype.kind == "f"), name
    for key in ("runs", "total_runs", "converged", "diverged", "not_converged", "fingerprint", "columns"):
        assert merged.metadata[key] == single.metadata[key], key
    assert merged.metadata["shard"] is None
