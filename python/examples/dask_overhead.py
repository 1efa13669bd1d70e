"""What Dask adds to the example's sweep, by chunk size: 64 designs (an 8 x 8 grid over B and
L0) on a LocalCluster of one worker with one thread, against the same chunks answered in this
process. The overhead is the cluster's time less the in-process time, as a fraction of the
in-process time: the median over `REPEATS` rounds of each round's difference, every chunk
size in every round (the machine's speed drifts by a fifth from one second to the next).

    python python/examples/dask_overhead.py scenes/paper.toml

docs/performance.md ("Dask") records its output.
"""

import sys
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import dea_toolkit as dea
from dask_sweep import analyse, chunks, grid, sweep

REPEATS = 9


def timed(f):
    """The wall-clock time of f(), in s."""
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


SIZES = (1, 2, 4, 8, 64)


def main(path):
    scene = dea.Scene.load(path)
    designs = grid(np.linspace(0.030, 0.040, 8), np.linspace(0.024, 0.032, 8))
    with LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        client.submit(analyse, scene, designs[:1]).result()  # the worker imports the module
        # Every size in every round, so that the machine's drift falls on all of them alike.
        runs = {size: [] for size in SIZES}
        for _ in range(REPEATS):
            for size in SIZES:
                parts = chunks(designs, size)
                runs[size].append((
                    timed(lambda: [analyse(scene, p) for p in parts]),
                    timed(lambda: sweep(client, scene, designs, chunk=size)),
                ))
    print("chunk, tasks, in-process s, on the cluster s, per task ms, overhead")
    for size, pairs in runs.items():
        tasks = len(chunks(designs, size))
        local = float(np.median([a for a, _ in pairs]))
        extra = float(np.median([b - a for a, b in pairs]))
        print(f"{size}, {tasks}, {local:.3f}, {local + extra:.3f}, "
              f"{1e3 * extra / tasks:.2f}, {100 * extra / local:.1f} %")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "scenes/paper.toml")
