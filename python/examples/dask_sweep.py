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
as its TOML text and the keys set on it, and each task carries the scene and a chunk of
designs (their keys), which the worker answers in one `Scene.batch` call; the workers need
only `pip install ./python` in their environment. No scheduler of our own: Dask's does the
work.
"""

import itertools
import sys

import numpy as np
from dask.distributed import Client, LocalCluster

import dea_toolkit as dea

FREQUENCIES = list(np.linspace(20.0, 28.0, 33))

# Designs a task: enough that Dask's cost of a task (some 2 ms) stays under a tenth of the
# task's work (some 6 ms a design; docs/performance.md, "Dask").
CHUNK = 8


def grid(frame_radii, support_lengths):
    """The keys of each design of the grid."""
    return [
        {"actuator.frame_radius": b, "actuator.support_length": l0}
        for b, l0 in itertools.product(frame_radii, support_lengths)
    ]


def analyse(scene, designs):
    """What each task computes, for a chunk of designs at once (in parallel, in Rust): the
    static failure and the 2 kV response's resonance; a design without an answer gets its
    error."""
    failures = scene.batch(designs, "failure")
    responses = scene.batch(designs, "response", amplitude=2000.0, frequencies=FREQUENCIES)
    rows = []
    for keys, f, r in zip(designs, failures, responses):
        if isinstance(f, Exception) or isinstance(r, Exception):
            rows.append(dict(keys, error=str(f if isinstance(f, Exception) else r)))
            continue
        rows.append(dict(
            keys,
            failure_mode=f["mode"],
            failure_voltage=f["voltage"],
            resonance_frequency=r["resonance"]["frequency"],
            resonance_amplitude=r["resonance"]["amplitude"],
        ))
    return rows


def chunks(designs, size):
    """The designs in chunks of `size`, in order."""
    return [designs[i:i + size] for i in range(0, len(designs), size)]


def sweep(client, scene, designs, chunk=CHUNK):
    """Maps `analyse` over chunks of the designs on the client's cluster; rows in grid order."""
    parts = chunks(designs, chunk)
    # pure=False: a sweep asked again is computed again, not taken from the last one.
    futures = client.map(analyse, [scene] * len(parts), parts, pure=False)
    return [row for part in client.gather(futures) for row in part]


def main(path):
    scene = dea.Scene.load(path)
    designs = grid([0.030, 0.035, 0.040], [0.024, 0.028, 0.032])
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        rows = sweep(client, scene, designs)
    keys = list(rows[0])
    print(",".join(keys))
    for r in rows:
        print(",".join(str(r[k]) for k in keys))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "scenes/paper.toml")
