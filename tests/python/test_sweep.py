"""Sweeps on Dask (python/cosim_sweep) over the `cosim run` task contract: a
LocalCluster sweep equals the same tasks run one after another, a killed worker's task
is rerun and gathered once, a failing task is reported while the others finish, a
rerun runs only what is missing, and the Parquet files carry units, params and GUIDs.
Run by `cargo xtask test`."""

import json
import os
import signal
import subprocess
import threading
import time
import zipfile
from pathlib import Path

import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest
from cosim_sweep import grid, local_cluster, random, sweep
from cosim_sweep.cli import cluster_for, load
from cosim_sweep.cli import main as cli_main
from dask.distributed import Client

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("COSIM_FMU_DIR", ROOT / "target" / "fmu"))
COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
GAINS = ROOT / "examples" / "sweep_gains.lua"
SLOW = ROOT / "tests" / "python" / "sweep" / "slow.lua"
ENV = {"COSIM_FMU_DIR": str(FMU_DIR)}

# Eight short campaigns: two AILC trials of 0.2 s each.
TASKS = [{"trials": 2, "T": 0.2, **p} for p in grid(gamma_scale=[0.5, 2], kd_scale=[0.5, 1, 1.5, 2])]


@pytest.fixture(scope="module")
def client():
    cluster = local_cluster(2)
    with Client(cluster) as c:
        yield c
    cluster.close()


def done_folders(output):
    return sorted(p for p in Path(output).iterdir() if (p / "_SUCCESS").is_file())


def sequential(script, params, output):
    for p in params:
        subprocess.run([COSIM, "run", str(script), "--params", json.dumps(p), "--output", str(output)],
                       check=True, capture_output=True, env={**os.environ, **ENV})


@pytest.fixture(scope="module")
def gains_sweep(client, tmp_path_factory):
    output = tmp_path_factory.mktemp("gains")
    table = sweep(GAINS, TASKS, client=client, output=output, env=ENV, cosim=COSIM, progress=False)
    return output, table


def test_a_local_cluster_sweep_equals_the_same_tasks_run_one_after_another(gains_sweep, tmp_path):
    output, table = gains_sweep
    assert (table["status"] == "done").all(), table[["status", "error"]]
    assert len(table) == len(TASKS) * 3, "the baseline and two trials per task"
    sequential(GAINS, TASKS, tmp_path)
    parallel, alone = done_folders(output), done_folders(tmp_path)
    assert [p.name for p in parallel] == [p.name for p in alone], "the same task keys and FMU digests"
    for a, b in zip(parallel, alone):
        for name in ("summary.parquet", "last_trial.parquet"):
            assert pq.read_table(a / name).equals(pq.read_table(b / name)), (a.name, name)
    # The gathered rows are the tasks' own rows beside their params, in the params' order.
    for k, p in enumerate(TASKS):
        rows = table.iloc[3 * k:3 * k + 3]
        assert (rows[list(p)] == pd.Series(p)).all().all()
        own = pd.read_parquet(Path(rows["task"].iloc[0]) / "summary.parquet")
        assert rows[own.columns].reset_index(drop=True).equals(own)
    # Different gains give different learning: the table is not one task copied.
    last = table[table["trial"] == 2]
    assert last["rms_e2"].nunique() == len(TASKS)


def test_a_rerun_runs_only_what_is_missing(client, gains_sweep):
    output, _ = gains_sweep
    before = {p.name: (p / "_SUCCESS").stat().st_mtime_ns for p in done_folders(output)}
    again = sweep(GAINS, TASKS, client=client, output=output, env=ENV, cosim=COSIM, progress=False)
    assert (again["status"] == "skipped").all()
    assert {p.name: (p / "_SUCCESS").stat().st_mtime_ns for p in done_folders(output)} == before
    # An interrupted sweep: one task's results are gone; only that task runs again.
    lost = sorted(before)[3]
    for f in (output / lost).iterdir():
        f.unlink()
    (output / lost).rmdir()
    resumed = sweep(GAINS, TASKS, client=client, output=output, env=ENV, cosim=COSIM, progress=False)
    ran = resumed.drop_duplicates("task")
    assert (ran["status"] == "done").sum() == 1 and (ran["status"] == "skipped").sum() == len(TASKS) - 1
    assert ran.loc[ran["status"] == "done", "task"].iloc[0].endswith(lost)
    assert {p.name for p in done_folders(output)} == set(before)


def test_parquet_carries_units_params_and_guids_and_reads_back_exactly(gains_sweep):
    output, table = gains_sweep
    folder = Path(table["task"].iloc[0])
    trial = pq.read_table(folder / "last_trial.parquet")
    schema = trial.schema
    assert schema.names[0] == "time" and schema.field("time").metadata[b"unit"] == b"s"
    assert schema.field("plant.theta1").metadata[b"unit"] == b"rad"
    assert schema.field("ctrl.tau2").metadata[b"unit"] == b"N.m"
    assert b"description" in schema.field("ctrl.e2").metadata
    meta = schema.metadata
    assert json.loads(meta[b"cosim.params"]) == TASKS[0]
    assert meta[b"cosim.trial"] == b"2"
    guids = {f["model"]: f["guid"] for f in json.loads(meta[b"cosim.fmus"])}
    for model in ("RigidFlexManipulator3D", "AILCController"):
        with zipfile.ZipFile(FMU_DIR / f"{model}.fmu") as z:
            assert f'guid="{guids[model]}"' in z.read("modelDescription.xml").decode()
    task_meta = json.loads((folder / "meta.json").read_text())
    assert sorted(f["guid"] for f in task_meta["fmus"]) == sorted(guids.values())
    # pyarrow, pandas and polars read the summary back with the CSV's exact values.
    csv = pd.read_csv(folder / "summary.csv")
    assert pd.read_parquet(folder / "summary.parquet").equals(csv)
    assert pl.read_parquet(folder / "summary.parquet").to_pandas().equals(csv)
    assert pq.read_table(folder / "summary.parquet").to_pandas().equals(csv)
    assert pq.read_schema(folder / "summary.parquet").field("rms_e2").metadata[b"unit"] == b"rad"


def test_a_failing_task_is_reported_with_its_params_while_the_others_finish(client, tmp_path):
    tasks = [{"id": 1, "seconds": 0.05}, {"id": 2, "seconds": "not a number"}, {"id": 3, "seconds": 0.05}]
    table = sweep(SLOW, tasks, client=client, output=tmp_path, cosim=COSIM, progress=False)
    assert list(table["status"]) == ["done", "failed", "done"]
    bad = table.iloc[1]
    assert bad["id"] == 2 and bad["seconds"] == "not a number"
    assert "slow.lua:8" in bad["error"] and "compare" in bad["error"], bad["error"]
    meta = json.loads((Path(bad["task"]) / "meta.json").read_text())
    assert meta["status"] == "failed" and meta["params"] == tasks[1]
    assert not (Path(bad["task"]) / "_SUCCESS").exists()


def test_a_worker_killed_mid_task_has_its_task_rerun_and_gathered_once(client, tmp_path):
    tasks = [{"id": k, "seconds": 1.5} for k in range(4)]
    killed = []

    def kill_a_busy_worker():
        # Both workers are busy once two tasks are staging; kill one of them.
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and len(list(tmp_path.glob(".staging-*"))) < 2:
            time.sleep(0.05)
        time.sleep(0.3)
        pids = client.run(os.getpid)
        pid = sorted(pids.values())[0]
        os.kill(pid, signal.SIGKILL)
        killed.append(pid)

    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    table = sweep(SLOW, tasks, client=client, output=tmp_path, cosim=COSIM, progress=False)
    killer.join()
    client.wait_for_workers(2, timeout=60)
    assert killed, "a worker was killed"
    assert list(table["status"]) == ["done"] * 4, table[["status", "error"]]
    assert list(table["id"]) == [0, 1, 2, 3], "one row per task, none duplicated"
    assert len(done_folders(tmp_path)) == 4 and table["task"].nunique() == 4
    # The killed worker's cosim went down with it (--exit-with-parent) and never
    # finished: its staging folder is left, not renamed into place (an orphan that ran
    # on would have finished by now and left none).
    time.sleep(2.0)
    assert len(list(tmp_path.glob(".staging-*"))) == 1


def test_grid_and_random_build_params_lists():
    assert grid(a=[1, 2], b=["x", "y"]) == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 2, "b": "x"}, {"a": 2, "b": "y"}]
    draws = random(200, seed=7, g=(1.0, 2.0), k=("log", 0.01, 100.0), n=[1, 2, 3])
    assert draws == random(200, seed=7, g=(1.0, 2.0), k=("log", 0.01, 100.0), n=[1, 2, 3])
    assert all(1 <= d["g"] <= 2 and 0.01 <= d["k"] <= 100 and d["n"] in (1, 2, 3) for d in draws)
    logs = sorted(d["k"] for d in draws)
    assert logs[50] < 1 < logs[150], "log-uniform: about half the draws below the geometric middle"
    with pytest.raises(TypeError):
        grid(a=5)


def test_the_cli_plans_runs_and_gathers_a_toml_sweep_and_draws_the_heat_map(tmp_path, monkeypatch, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(f"""
script = "{GAINS}"
output = "{tmp_path / 'out'}"
[params]
trials = 2
T = 0.1
[grid]
gamma_scale = [0.5, 2]
kd_scale = [1, 2]
[cluster]
kind = "local"
workers = 2
[figure]
file = "map.png"
x = "gamma_scale"
y = "kd_scale"
value = "rms_e2"
""")
    monkeypatch.setenv("COSIM_FMU_DIR", str(FMU_DIR))
    assert cli_main(["plan", str(spec), "--cosim", COSIM]) == 0
    assert capsys.readouterr().out.count("to run ") == 4
    assert cli_main(["run", str(spec), "--cosim", COSIM]) == 0
    gathered = pd.read_parquet(tmp_path / "out" / "sweep.parquet")
    assert len(gathered) == 4 * 3 and (gathered["status"] == "done").all()
    png = (tmp_path / "out" / "map.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    capsys.readouterr()
    assert cli_main(["plan", str(spec), "--cosim", COSIM]) == 0
    assert capsys.readouterr().out.count("done ") == 4
    # Gathering runs nothing; a grid axis narrowed by --set to one value is one column.
    assert cli_main(["gather", str(spec), "--cosim", COSIM, "--set", "kd_scale=2"]) == 0
    narrowed = pd.read_parquet(tmp_path / "out" / "sweep.parquet")
    assert set(narrowed["kd_scale"]) == {2} and (narrowed["status"] == "skipped").all() and len(narrowed) == 2 * 3


def test_the_documented_slurm_recipe_renders_a_job_script():
    cluster, jobs = cluster_for(load(str(ROOT / "examples" / "sweep_slurm.toml"))["cluster"])
    try:
        script = cluster.job_script()
    finally:
        cluster.close()
    assert jobs == 4
    for line in ("#SBATCH -p compute", "#SBATCH -A my-project", "#SBATCH --cpus-per-task=16", "#SBATCH --exclusive",
                 "#SBATCH -t 02:00:00"):
        assert line in script, script
    assert "--nworkers 16" in script and "--nthreads 1" in script, "one single-threaded worker per core"
