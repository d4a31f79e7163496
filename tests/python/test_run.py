"""icetraj.run: the samples, footprint, trajectories and summary of icetraj-batch, bit for bit, with
nothing written unless asked."""
import csv
import json
import os
import threading
import time

import numpy as np
import pytest

import icetraj


def read_csv(path):
    """A CSV that icetraj wrote, by column, every number parsed exactly (the text is the shortest
    that reads back, so float() gives the very bits)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_bits(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def check_samples(result, folder):
    names, rows = read_csv(folder / "samples.csv")
    assert list(result.samples) == names
    for k, name in enumerate(names):
        text = [r[k] for r in rows]
        got = result.samples[name]
        if name in ("status", "reason"):
            assert list(got) == text, name
        elif got.dtype == bool:
            assert list(got.astype(int).astype(str)) == text, name
        else:
            assert same_bits(got, [float(t) for t in text]), name


def check_footprint(result, folder):
    names, rows = read_csv(folder / "footprint.csv")
    assert list(result.footprint) == names
    for k, name in enumerate(names):
        assert same_bits(result.footprint[name], [float(r[k]) for r in rows]), name


CASES = [("cases/uniform_2d_square_mc.yaml", 1500), ("cases/smoke/mesh_6dof_mc.yaml", 120)]


@pytest.mark.parametrize("path,samples", CASES)
def test_run_gives_what_icetraj_batch_writes(source_dir, run_batch, path, samples):
    folder = run_batch(source_dir / path, "--samples", str(samples), "--threads", "2")
    case = icetraj.load_case(source_dir / path)
    case["monte_carlo.samples"] = samples
    result = icetraj.run(case, threads=2)
    assert result.sample_count == samples
    check_samples(result, folder)
    check_footprint(result, folder)
    summary = json.loads((folder / "summary.json").read_text())
    for s in (summary, result.summary):
        del s["case"]["output"]  # the --out folder and --no-plots
    for key in ("case", "counts", "targets", "footprint", "failed_reasons", "samples", "seed", "impacts"):
        assert result.summary.get(key) == summary.get(key), key
    for k, traj in enumerate(result.trajectories):
        names, rows = read_csv(folder / "trajectories" / f"sample_{k}.csv")
        assert list(traj.dtype.names) == names
        for j, name in enumerate(names):
            assert same_bits(traj[name], [float(r[j]) for r in rows]), (k, name)
    assert len(result.trajectories) == len(list((folder / "trajectories").glob("sample_*.csv")))
    for t in summary["targets"]:
        p, low, high = result.probability(t["name"])
        assert (p, [low, high]) == (t["probability"], t["ci95"])


def test_out_writes_the_same_files_and_none_writes_nothing(source_dir, run_batch, tmp_path, monkeypatch):
    path = source_dir / "cases/uniform_2d_square_mc.yaml"
    folder = run_batch(path, "--samples", "300")
    case = icetraj.load_case(path)
    case["monte_carlo.samples"] = 300
    monkeypatch.chdir(tmp_path)  # output.dir is relative: out=None must not create it
    icetraj.run(case)
    assert list(tmp_path.iterdir()) == []
    out = tmp_path / "written"
    icetraj.run(case, out=out)
    for name in ("samples.csv", "footprint.csv"):
        assert (out / name).read_bytes() == (folder / name).read_bytes(), name
    assert (out / "summary.json").exists() and not (out / "plots").exists()


def test_results_by_column_and_errors(source_dir):
    case = icetraj.load_case(source_dir / "cases/uniform_2d_square_mc.yaml")
    case["monte_carlo.samples"] = 256
    r = icetraj.run(case, threads=1)
    assert r.samples["sample"].dtype == np.int64 and list(r.samples["sample"][:3]) == [0, 1, 2]
    assert r.samples["engine_inlet"].dtype == bool
    assert set(r.samples["status"]) <= {"crossed", "timeout", "impact", "failed", "left_domain"}
    assert r.samples["fragment.length"].dtype == np.float64
    p, low, high = r.probability("engine_inlet")
    assert p == r.samples["engine_inlet"].mean() and low <= p <= high
    with pytest.raises(icetraj.InputError, match='no target "inlet" in the case \\(targets: engine_inlet\\)'):
        r.probability("inlet")
    with pytest.raises(icetraj.InputError, match="threads"):
        icetraj.run(case, threads=-1)
    with pytest.raises(icetraj.InputError):
        icetraj.run(case, threads="2")
    with pytest.raises(TypeError):
        icetraj.run(42)


def test_to_pandas(source_dir):
    pandas = pytest.importorskip("pandas")
    case = icetraj.load_case(source_dir / "cases/uniform_2d_square_mc.yaml")
    case["monte_carlo.samples"] = 50
    df = icetraj.run(case).to_pandas()
    assert isinstance(df, pandas.DataFrame) and len(df) == 50


def test_the_gil_is_released_while_the_campaign_runs(source_dir):
    case = icetraj.load_case(source_dir / "cases/uniform_2d_square_mc.yaml")
    case["monte_carlo.samples"] = 20000
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.01)
    try:
        start = time.perf_counter()
        icetraj.run(case, threads=1)
        end = time.perf_counter()
    finally:
        done.set()
        t.join()
    # A run that held the GIL would let the ticker tick only before and after it (none inside).
    inside = [x for x in ticks if start < x < end]
    assert end - start > 0.05 and len(inside) >= 10, (len(inside), end - start)
