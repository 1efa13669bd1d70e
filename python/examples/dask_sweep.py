"""A design sweep on Dask: the failure voltage and the 2 kV frequency response of each design
of a grid over the frame radius B and the support length L0, computed on the workers of a
cluster and gathered into one table.

Run here, on a cluster of local processes:

    python python/examples/dask_sweep.py scenes/paper.toml

On a Slurm cluster, only the cluster changes (dask-jobqueue, `pip install dask-jobqueue`):

    from dask_jobqueue import SLURMCluster
    cluster = SLURMCluster(cores=8, memory="16GB", walltime="01:00:00")
    cluster.scale(jobs=10)          # ten batch jobs of eight workers' cores each
    client = Client(cluster)

(`PBSCluster`, `SGECluster`, and `dask_kubernetes.KubeCluster` the same way.) A scene pickles
as its TOML text and the keys set on it, so each task carries its own design; the workers need
only `pip install ./python` in their environment. No scheduler of our own: Dask's does the
work.
"""

import itertools
import sys

import numpy as np
from dask.distributed import Client, LocalCluster

import dea_toolkit as dea

FREQUENCIES = list(np.linspace(20.0, 28.0, 33))


def grid(scene, frame_radii, support_lengths):
    """One scene per design of the grid, with its keys."""
    return [
        ({"actuator.frame_radius": b, "actuator.support_length": l0},
         scene.with_values({"actuator.frame_radius": b, "actuator.support_length": l0}))
        for b, l0 in itertools.product(frame_radii, support_lengths)
    ]


def analyse(scene):
    """What each task computes: the static failure and the 2 kV response's resonance."""
    f = scene.failure()
    r = scene.response(2000.0, FREQUENCIES)
    return {
        "failure_mode": f["mode"],
        "failure_voltage": f["voltage"],
        "resonance_frequency": r["resonance"]["frequency"],
        "resonance_amplitude": r["resonance"]["amplitude"],
    }


def sweep(client, designs):
    """Maps `analyse` over the designs on the client's cluster; rows in grid order."""
    futures = client.map(analyse, [s for _, s in designs])
    results = client.gather(futures)
    return [dict(keys, **result) for (keys, _), result in zip(designs, results)]


def main(path):
    scene = dea.Scene.load(path)
    designs = grid(scene, [0.030, 0.035, 0.040], [0.024, 0.028, 0.032])
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        rows = sweep(client, designs)
    keys = list(rows[0])
    print(",".join(keys))
    for r in rows:
        print(",".join(str(r[k]) for k in keys))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "scenes/paper.toml")
