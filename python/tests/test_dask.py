"""The Dask example's sweep on a LocalCluster of two workers equals the serial loop, value for
value."""

import importlib.util

from conftest import ROOT

spec = importlib.util.spec_from_file_location("dask_sweep", ROOT / "python" / "examples" / "dask_sweep.py")
example = importlib.util.module_from_spec(spec)
spec.loader.exec_module(example)


def test_a_sweep_on_two_workers_equals_the_serial_loop(paper):
    from dask.distributed import Client, LocalCluster

    designs = example.grid(paper, [0.030, 0.040], [0.024, 0.028])
    serial = [dict(keys, **example.analyse(s)) for keys, s in designs]
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        rows = example.sweep(client, designs)
    assert rows == serial
    assert len(rows) == 4 and all(r["failure_voltage"] > 0 for r in rows)
