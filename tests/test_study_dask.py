"""Studies on a real dask.distributed LocalCluster (loopback, worker processes): the same results
with 1 and 2 workers and with the local process pool, and a worker killed mid-study loses nothing.

The evaluator here is `slow_toy`: a closed-form margin of the varied design values plus a short
sleep, so tasks are in flight on every worker when one is killed. The physics evaluators are
tested in test_study_evaluators.py; this file tests the execution machinery."""
from __future__ import annotations

import os
import sqlite3
import time
from pathlib import Path

import pytest

from ligafab.cosim.study import load_study, run_study

DESIGN = Path(__file__).resolve().parents[1] / "recipes" / "designs" / "micromanipulator.yaml"


def crash_once(design):
    """slow_toy, except that the first worker process to evaluate friction above 0.55 dies."""
    marker = Path(os.environ["LIGAFAB_TEST_MARKER"])
    if design.motor.friction > 0.55 and not marker.exists():
        marker.write_text("crashed")
        os._exit(1)
    return slow_toy(design)


def slow_toy(design):
    """Margins that depend on the sample's overrides: beam length over 2.99 mm, friction below 0.6."""
    time.sleep(float(os.environ.get("LIGAFAB_TEST_DELAY", "0.05")))
    m = {"length": (design.actuator.beam_length - 2.99e-3) / 2.99e-3 * 100,
         "friction": 0.6 - design.motor.friction,
         "thickness": design.metrology.thickness["L2"] / 20e-6 - 0.95}
    return {"verdict": "pass" if min(m.values()) >= 0 else "fail", "margins": m}


def write_study(folder: Path, samples=12, seed=11, evaluator="test_study_dask:slow_toy") -> Path:
    path = folder / "toy-study.yaml"
    path.write_text(f"""kind: study
name: toy
design: {DESIGN}
evaluator: {evaluator}
samples: {samples}
seed: {seed}
vary:
  actuator.beam_length: {{distribution: normal, std: 10 um}}
  motor.friction: {{distribution: uniform, low: 0.4, high: 0.7}}
  metrology.thickness.L2: {{distribution: normal, relative: true, std: 4 %}}
grid:
  actuator.n_pairs: [1, 2]
""", encoding="utf-8")
    return path


def stored(out: Path):
    db = sqlite3.connect(out / "results.sqlite")
    try:
        return db.execute("SELECT idx, seed, rng_key, inputs, verdict, margins, error FROM samples"
                          " ORDER BY idx").fetchall()
    finally:
        db.close()


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return load_study(write_study(tmp_path_factory.mktemp("study")))


@pytest.fixture(scope="module")
def reference(study, tmp_path_factory):
    """The local process pool (default executor), two processes."""
    out = tmp_path_factory.mktemp("local")
    run = run_study(study, out, workers=2, progress=False)
    assert run.stored == study.size == 24 and run.info["executor"] == "local"
    return out


def _cluster(n):
    from distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=40)
    return cluster, Client(cluster, set_as_default=False)


def test_same_results_with_one_and_two_dask_workers_and_local(study, reference, tmp_path):
    expected = stored(reference)
    assert len(expected) == 24 and {r[4] for r in expected} == {"pass", "fail"}
    for n in (1, 2):
        cluster, client = _cluster(n)
        try:
            out = tmp_path / f"dask{n}"
            # one worker: by scheduler address (what `ligafab sweep --scheduler` does); two: a client
            how = {"scheduler": cluster.scheduler_address} if n == 1 else {"client": client}
            run = run_study(study, out, progress=False, **how)
            assert run.info["executor"] == "dask" and run.info["workers"] == n
        finally:
            client.close()
            cluster.close()
        assert stored(out) == expected
        assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()


def test_killed_worker_mid_study_every_sample_exactly_once(study, reference, tmp_path):
    import signal
    cluster, client = _cluster(2)
    pids = client.run(os.getpid)  # worker address -> worker process id
    killed = {}

    def kill_one_worker(result, store):
        if killed or store.count()[0] < 3:
            return
        busy = {addr: keys for addr, keys in client.processing().items() if keys}
        if not busy:  # between two tasks on both workers: try again after the next result
            return
        addr = sorted(busy)[0]
        killed["addr"], killed["in_flight"] = addr, list(busy[addr])
        os.kill(pids[addr], signal.SIGKILL)  # the worker process dies with its tasks in flight

    try:
        run = run_study(study, tmp_path / "out", client=client, progress=False, on_result=kill_one_worker)
        assert killed and killed["in_flight"], "a worker was killed with tasks in flight"
        assert run.stored == study.size and run.skipped == 0
    finally:
        client.close()
        cluster.close()
    rows = stored(tmp_path / "out")
    assert [r[0] for r in rows] == list(range(study.size))  # each index once, none missing
    assert rows == stored(reference)


def test_unreachable_scheduler_fails_at_once(study, tmp_path):
    import socket
    from ligafab.errors import LigafabError
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.monotonic()
    with pytest.raises(LigafabError, match=f"cannot reach the Dask scheduler at tcp://127.0.0.1:{port}"):
        run_study(study, tmp_path / "out", scheduler=f"tcp://127.0.0.1:{port}", progress=False)
    assert time.monotonic() - t0 < 6
    assert not (tmp_path / "out").exists()  # nothing ran, nothing was written


def test_local_pool_survives_a_dying_worker(study, reference, tmp_path, monkeypatch):
    """A local worker process that dies breaks the process pool: it is rebuilt and the samples it
    held run again; the results equal the reference run."""
    monkeypatch.setenv("LIGAFAB_TEST_MARKER", str(tmp_path / "crashed"))
    crashing = load_study(write_study(tmp_path, evaluator="test_study_dask:crash_once"))
    assert [crashing.inputs(i) for i in range(crashing.size)] == [study.inputs(i) for i in range(study.size)]
    run = run_study(crashing, tmp_path / "out", workers=2, progress=False)
    assert (tmp_path / "crashed").exists() and run.info["pool_rebuilds"] >= 1
    assert stored(tmp_path / "out") == stored(reference)
