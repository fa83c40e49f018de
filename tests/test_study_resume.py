"""A study killed midway (SIGKILL of the `ligafab sweep` process group) and started again finishes
with the same results as an uninterrupted run: stored samples are skipped, none is lost or doubled."""
from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

from ligafab.cosim.study import load_study, run_study

from test_study_dask import stored, write_study

TESTS = Path(__file__).resolve().parent


def _sweep(study_file, out, **popen):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
               LIGAFAB_TEST_DELAY="0.1")
    cmd = [sys.executable, "-m", "ligafab", "sweep", str(study_file), "--out", str(out),
           "--workers", "2", "--no-progress"]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **popen)


def _count(out: Path) -> int:
    try:
        db = sqlite3.connect(out / "results.sqlite", timeout=5)
        try:
            return db.execute("SELECT COUNT(*) FROM samples").fetchone()[0]
        finally:
            db.close()
    except sqlite3.OperationalError:
        return 0


def test_killed_and_restarted_study_matches_uninterrupted(tmp_path):
    study_file = write_study(tmp_path, samples=15, seed=5)
    study = load_study(study_file)
    out = tmp_path / "out"
    proc = _sweep(study_file, out, start_new_session=True)  # own process group: pool workers too
    try:
        deadline = time.monotonic() + 60
        while _count(out) < 6:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the study made no progress"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    partial = _count(out)
    assert 6 <= partial < study.size and not (out / "summary.json").exists()

    proc = _sweep(study_file, out)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr.decode()
    assert f"{partial} resumed from the store" in stdout.decode()

    reference = tmp_path / "reference"
    os.environ["LIGAFAB_TEST_DELAY"] = "0"
    try:
        run_study(study, reference, workers=1, progress=False)
    finally:
        del os.environ["LIGAFAB_TEST_DELAY"]
    assert [r[0] for r in stored(out)] == list(range(study.size))
    assert stored(out) == stored(reference)
    for name in ("results.csv", "results.parquet"):
        assert (out / name).read_bytes() == (reference / name).read_bytes()


def test_results_of_another_study_are_never_mixed_in(tmp_path):
    """The store belongs to one study (digest of study, design and evaluator texts)."""
    import pytest
    from ligafab.errors import LigafabError
    out = tmp_path / "out"
    first = load_study(write_study(tmp_path, samples=2, seed=5))
    os.environ["LIGAFAB_TEST_DELAY"] = "0"
    try:
        run_study(first, out, workers=1, progress=False, only=[0])
        (tmp_path / "other").mkdir()
        other = load_study(write_study(tmp_path / "other", samples=2, seed=6))
        with pytest.raises(LigafabError, match="different study"):
            run_study(other, out, workers=1, progress=False, only=[0])
        again = run_study(first, out, workers=1, progress=False, only=[0])
        assert again.skipped == 1 and again.stored == 0
    finally:
        del os.environ["LIGAFAB_TEST_DELAY"]
