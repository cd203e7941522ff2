"""The sweep benchmark (`cargo xtask bench sweep`): N short campaigns of
examples/sweep_gains.lua on this machine, in one run, five ways: `cosim run` tasks one
after another, the same campaigns in one cosim process on 1 and 2 threads
(cosim.parallel, no task files), and Dask LocalClusters of 1 and 2 worker processes
(started before the clock). Prints throughput, parallel efficiency and the task
contract's own cost per task (process start, FMU extraction, hashing, Parquet/CSV and
meta writes): campaigns of one 1 ms trial run as tasks one after another against the
same in one process, as a share of one paper campaign (15 trials x 10 s) timed in the
same run. Each way keeps its fastest of the
rounds. `--quick` keeps the code working; `--stop T` sets the trials' length (2 s by
default; 10 for the paper's). Not a test: figures to read."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .sweep import find_cosim, grid, local_cluster, sweep

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "examples" / "sweep_gains.lua"
PARALLEL = ROOT / "examples" / "sweep_gains_parallel.lua"


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    gammas, kds = ([0.5, 2], [0.5, 2]) if quick else ([0.25, 0.5, 1, 2], [0.5, 1, 1.5, 2])
    trials, stop, rounds = (2, 0.5, 1) if quick else (15, 2.0, 2)
    if "--stop" in argv:  # campaigns of another length, e.g. the paper's 10 s
        stop = float(argv[argv.index("--stop") + 1])
    cosim = find_cosim()
    os.environ.setdefault("COSIM_FMU_DIR", str(ROOT / "target" / "fmu"))
    tasks = [{"trials": trials, "T": stop, **p} for p in grid(gamma_scale=gammas, kd_scale=kds)]
    n = len(tasks)
    scratch = Path(tempfile.mkdtemp(prefix="cosim-bench-sweep-"))
    fresh = iter(range(1_000_000))

    def folder() -> Path:
        return scratch / f"run{next(fresh)}"

    def sequential(tasks=tasks) -> float:
        out = folder()
        started = time.perf_counter()
        for p in tasks:
            subprocess.run([cosim, "run", str(SCRIPT), "--params", json.dumps(p), "--output", str(out)],
                           check=True, capture_output=True)
        return time.perf_counter() - started

    def in_process(threads: int, trials=trials, stop=stop) -> float:
        args = [str(trials), str(stop), ",".join(map(str, gammas)), ",".join(map(str, kds)), str(threads)]
        started = time.perf_counter()
        subprocess.run([cosim, "--output", str(folder()), str(PARALLEL), *args], check=True, capture_output=True)
        return time.perf_counter() - started

    from dask.distributed import Client

    clusters = {}
    for workers in (1, 2):
        cluster = local_cluster(workers)
        clusters[workers] = (cluster, Client(cluster))

    def dask(workers: int) -> float:
        started = time.perf_counter()
        table = sweep(SCRIPT, tasks, client=clusters[workers][1], output=folder(), cosim=cosim, progress=False)
        elapsed = time.perf_counter() - started
        if not (table["status"] == "done").all():
            raise SystemExit(f"the Dask sweep failed: {table[['status', 'error']]}")
        return elapsed

    ways = {
        "cosim run, one after another": sequential,
        "one cosim, 1 thread (cosim.parallel)": lambda: in_process(1),
        "one cosim, 2 threads (cosim.parallel)": lambda: in_process(2),
        "Dask LocalCluster, 1 worker": lambda: dask(1),
        "Dask LocalCluster, 2 workers": lambda: dask(2),
    }
    # The contract's own cost, from campaigns of one 1 ms trial (their compute is
    # negligible): tasks one after another against the same campaigns in one process.
    tiny = [{**p, "trials": 1, "T": 0.001} for p in tasks]
    ways["tiny: cosim run, one after another"] = lambda: sequential(tiny)
    ways["tiny: one cosim, 1 thread"] = lambda: in_process(1, 1, 0.001)
    best = {name: float("inf") for name in ways}
    try:
        for _ in range(rounds):
            for name, way in ways.items():
                best[name] = min(best[name], way())
        paper_out = folder()
        subprocess.run([cosim, "run", str(SCRIPT), "--params", json.dumps({"trials": 15, "T": 10}), "--output", str(paper_out)],
                       check=True, capture_output=True)
        (meta,) = [json.loads(m.read_text()) for m in paper_out.glob("*/meta.json")]
        paper = meta["wall_time"]
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()

    print(f"Sweep of {n} campaigns ({trials} AILC trials x {stop} s after the PD baseline, h = 0.25 ms), "
          f"{os.cpu_count()} cores, fastest of {rounds} round(s)")
    print(f"{'way':40} {'wall s':>8} {'campaigns/s':>12} {'vs 1 worker':>12}")
    pairs = {"one cosim, 2 threads (cosim.parallel)": "one cosim, 1 thread (cosim.parallel)",
             "Dask LocalCluster, 2 workers": "Dask LocalCluster, 1 worker"}
    for name, seconds in best.items():
        if name.startswith("tiny"):
            continue
        ratio = f"{best[pairs[name]] / seconds:11.2f}x" if name in pairs else ""
        print(f"{name:40} {seconds:8.3f} {n / seconds:12.2f} {ratio:>12}")
    overhead = (best["tiny: cosim run, one after another"] - best["tiny: one cosim, 1 thread"]) / n
    print(f"task contract's own cost: {overhead * 1e3:.1f} ms per task = {100 * overhead / paper:.1f} % of one paper "
          f"campaign ({paper:.3f} s in-process, timed in this run)")
    dask1 = best["Dask LocalCluster, 1 worker"] / n - best["cosim run, one after another"] / n
    print(f"Dask's own cost on top: {dask1 * 1e3:.1f} ms per task (1 worker against sequential cosim run)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
