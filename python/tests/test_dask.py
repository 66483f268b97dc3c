"""Monte Carlo runs and sweeps on a dask.distributed LocalCluster of two worker
processes give exactly the serial results."""

from __future__ import annotations

import pytest

import cascade_juggling as cj

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


MC = dict(pattern="531", beat=0.25, dwell_ratio=0.4, sigma_time=0.004, sigma_speed=0.02, trials=120, throws=80, seed=5)


def test_montecarlo_on_a_cluster_equals_the_serial_run(client):
    serial = cj.montecarlo(**MC)
    assert cj.montecarlo(**MC, client=client) == serial
    assert cj.montecarlo(**MC, client=client, shards=7) == serial
    assert len(client.scheduler_info()["workers"]) == 2


def test_a_sweep_on_a_cluster_equals_the_serial_sweep(client):
    values = [30, 45, 60, 75]
    kw = dict(balls=3, beat=0.25, speed=6, quadratic_drag=0.01)
    serial = cj.sweep(cj.stability, "angle", values, **kw)
    assert cj.sweep(cj.stability, "angle", values, client=client, **kw) == serial
    runs = cj.sweep(cj.montecarlo, "sigma_time", [0.002, 0.008], client=client, **{k: v for k, v in MC.items() if k != "sigma_time"})
    assert runs[1] == cj.montecarlo(**{**MC, "sigma_time": 0.008})


def test_a_sweep_run_with_a_client_is_refused_with_the_way_to_do_it(client):
    with pytest.raises(cj.ParameterError, match="sweep"):
        cj.montecarlo(**MC, sweep="sigma-time", values=[0.01], client=client)
