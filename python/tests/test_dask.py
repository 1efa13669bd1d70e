"""The Dask example's sweep, in chunks of designs on a LocalCluster of two workers, equals each
design asked alone, value for value."""

import importlib.util

from conftest import ROOT

spec = importlib.util.spec_from_file_location("dask_sweep", ROOT / "python" / "examples" / "dask_sweep.py")
example = importlib.util.module_from_spec(spec)
spec.loader.exec_module(example)


def test_a_sweep_on_two_workers_equals_the_serial_loop(paper):
    from dask.distributed import Client, LocalCluster

    designs = example.grid([0.030, 0.035, 0.040], [0.024, 0.028])
    # Each design alone, by the methods of its own scene.
    serial = []
    for keys in designs:
        s = paper.with_values(keys)
        f, r = s.failure(), s.response(2000.0, example.FREQUENCIES)
        serial.append(dict(
            keys,
            failure_mode=f["mode"],
            failure_voltage=f["voltage"],
            resonance_frequency=r["resonance"]["frequency"],
            resonance_amplitude=r["resonance"]["amplitude"],
        ))
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        # Chunks of 4: two tasks, the second shorter.
        rows = example.sweep(client, paper, designs, chunk=4)
    assert rows == serial
    assert len(rows) == 6 and all(r["failure_voltage"] > 0 for r in rows)
