"""Sweeps of cosim learning campaigns on Dask (see the repository README, "Sweeps on a
cluster"): `sweep` runs one `cosim run` process per params set on a Dask client and
returns a pandas DataFrame; `grid` and `random` build params lists; `gather` reads a
sweep's done tasks back; `heatmap` draws a value over a two-param grid."""

from .sweep import TaskCrashed, find_cosim, gather, grid, heatmap, join, local_cluster, random, run_task, sweep

__all__ = ["TaskCrashed", "find_cosim", "gather", "grid", "heatmap", "join", "local_cluster", "random", "run_task", "sweep"]
