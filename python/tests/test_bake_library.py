"""examples/python/bake_library.py on a LocalCluster of two workers: the
CLI's bytes, incremental re-runs, and a run killed midway that leaves only
whole assets and is completed by the next run."""
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest

import wavanim

TOOL = os.environ.get("WAVANIM_TOOL", "build/release/bake/wavanim")
SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python", "bake_library.py")
pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    """Eight clips in a tree: the demo walk at four lengths, twice over."""
    root = tmp_path_factory.mktemp("library")
    demos = tmp_path_factory.mktemp("demos")
    for i, frames in enumerate((120, 240, 360, 480)):
        subprocess.run([TOOL, "demo", "--export-only", "--frames", str(frames), "--output-dir", str(demos / str(i))], check=True,
                       stdout=subprocess.DEVNULL)
        for part in ("a", "b/deep"):
            os.makedirs(root / part, exist_ok=True)
            shutil.copy(demos / str(i) / "walk.bvh", root / part / f"walk{i}.bvh")
    return root


def run_library(library, out, *extra):
    return subprocess.run([sys.executable, SCRIPT, str(library), str(out), "--max-error", "0.05", *extra], capture_output=True, text=True,
                          env=dict(os.environ), timeout=300)


def test_bakes_the_cli_bytes_and_skips_what_is_up_to_date(library, tmp_path):
    out = tmp_path / "out"
    first = run_library(library, out, "--report", str(tmp_path / "report.csv"))
    assert first.returncode == 0, first.stderr
    assert "8 clips: 8 baked" in first.stdout
    for part in ("a", "b/deep"):
        for i in range(4):
            cli = tmp_path / f"cli{i}.wclip"
            subprocess.run([TOOL, "bake", str(library / part / f"walk{i}.bvh"), "-o", str(cli), "--max-error", "0.05", "--quiet"], check=True)
            assert (out / part / f"walk{i}.wclip").read_bytes() == cli.read_bytes()
    assert len((tmp_path / "report.csv").read_text().splitlines()) == 9
    again = run_library(library, out)
    assert "8 clips: 8 up to date" in again.stdout, again.stdout
    # One input changed: only that clip is baked again.
    shutil.copy(library / "a" / "walk3.bvh", tmp_path / "keep.bvh")
    try:
        shutil.copy(library / "a" / "walk0.bvh", library / "a" / "walk3.bvh")
        third = run_library(library, out)
        assert "8 clips: 1 baked, 7 up to date" in third.stdout, third.stdout
    finally:
        shutil.copy(tmp_path / "keep.bvh", library / "a" / "walk3.bvh")


def test_a_killed_run_leaves_whole_assets_and_the_next_run_completes_it(library, tmp_path):
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, SCRIPT, str(library), str(out), "--max-error", "0.05"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and not any(f.endswith(".key") for _, _, fs in os.walk(out) for f in fs):
        time.sleep(0.02)
    os.killpg(process.pid, signal.SIGKILL)  # the scheduler and both workers, mid-run
    process.wait()
    keys = [os.path.join(r, f) for r, _, fs in os.walk(out) for f in fs if f.endswith(".key")]
    assert keys, "no clip finished before the kill"
    for r, _, fs in os.walk(out):
        for f in fs:
            path = os.path.join(r, f)
            if f.endswith(".wclip"):
                wavanim.Wclip(path)  # a whole asset: it loads
            elif f.endswith(".key"):
                assert os.path.exists(path[: -len(".key")])
            else:
                # A bake's own temporary, cut off by the kill, is all that may remain: never under an asset's name.
                assert f.startswith(".") or "tmp" in f, path
    done = sum(1 for r, _, fs in os.walk(out) for f in fs if f.endswith(".wclip") and os.path.exists(os.path.join(r, f) + ".key"))
    rerun = run_library(library, out)
    assert rerun.returncode == 0, rerun.stderr
    expected = f"8 clips: {8 - done} baked, {done} up to date" if done < 8 else "8 clips: 8 up to date"
    assert expected in rerun.stdout, (rerun.stdout, done)


def data_dir():
    for candidate in (os.environ.get("WAVANIM_DATA"), os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data")):
        if candidate and os.path.isdir(os.path.join(candidate, "cmu-amc")):
            return candidate
    return None


def test_real_clips_bake_to_the_bytes_of_wavanim_bake_dir(tmp_path):
    """On CMU subject 49 of ../shared/data (three AMC clips): the library bake
    on two workers writes the same files as `wavanim bake DIR -o OUTDIR`."""
    data = data_dir()
    if not data:
        pytest.skip("../shared/data not found (set WAVANIM_DATA to the data folder)")
    subject = os.path.join(data, "cmu-amc", "49")
    result = run_library(subject, tmp_path / "dask")
    assert result.returncode == 0, result.stderr
    subprocess.run([TOOL, "bake", subject, "-o", str(tmp_path / "cli"), "--max-error", "0.05", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    assets = sorted(f for f in os.listdir(tmp_path / "dask") if f.endswith(".wclip"))
    assert len(assets) == 3
    for name in assets:
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name

