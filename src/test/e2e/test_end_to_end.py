"""End to end across the modules: the Python gateway replays the shipped ACES bag into
the Storm topology (local mode: embedded ZooKeeper, Qpid broker and LocalCluster, launched by
`./stormslam map`), and the outputs equal the serial core's on the same readings, byte for
byte. This is the README's main job. The serial core maps the bag itself (the launcher has the
gateway convert it), and a bad input stops either mode with one line and exit status 2."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
LAUNCHER = ROOT / "stormslam"


def run(*args: str, timeout: float, **environment: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, **environment)
    env.pop("STORMSLAM_BROKER_URL", None)  # the embedded default, whatever the caller has
    return subprocess.run([str(LAUNCHER), *args], cwd=ROOT, env=env, timeout=timeout,
                          capture_output=True, text=True)


@pytest.fixture(scope="module")
def distributed(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("distributed")
    r = run("map", "data/aces.orig.bag", "--parallelism", "2", "--particles", "10",
            "--no-progress", "--out", str(out), timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


@pytest.fixture(scope="module")
def serial(distributed, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("serial")
    # the same bag: both paths have the gateway convert it (one bag reader, pairing and tf)
    r = run("map", "data/aces.orig.bag", "--serial", "--particles", "10",
            "--no-progress", "--out", str(out), timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


@pytest.mark.parametrize("name", ["trajectory.tum", "map.pgm", "map.yaml", "config.yaml"])
def test_outputs_equal_the_serial_core(distributed, serial, name):
    assert (distributed / name).read_bytes() == (serial / name).read_bytes()


def test_every_reading_has_a_pose_and_a_timing_trace(distributed):
    poses = (distributed / "trajectory.tum").read_text().splitlines()
    assert len(poses) == 7374  # the bag's scans
    header, *rows = (distributed / "timings.csv").read_text().splitlines()
    for column in ("latency_ms", "total_ms", "compute_max_ms", "imbalance_ms", "resample_ms",
                   "transfer_ms", "bytes_moved", "io_ms", "gc_ms"):
        assert column in header.split(","), column
    assert len(rows) == 7374


def test_the_run_says_how_many_readings_the_filter_processed_as_the_serial_core_does(distributed, serial):
    # serial timings.csv: a row per reading, the step's columns empty where the gate skipped it
    processed = sum(1 for row in (serial / "timings.csv").read_text().splitlines()[1:]
                    if row.split(",")[2])
    run_json = json.loads((distributed / "run.json").read_text())
    assert run_json["steps"] == processed and 400 < processed < 7374, (run_json["steps"], processed)


def test_the_map_is_a_map(distributed):
    pgm = (distributed / "map.pgm").read_bytes()
    assert pgm.startswith(b"P5")
    occupied = pgm.count(0)
    assert occupied > 100, "walls were mapped"


def bad_inputs(tmp: Path) -> list[tuple[Path, str]]:
    cut = tmp / "cut.bag"
    cut.write_bytes((ROOT / "data" / "aces.orig.bag").read_bytes()[:300_000])
    empty = tmp / "empty.clf"
    empty.write_bytes(b"")
    return [(tmp / "nothere.clf", "nothere.clf: no such file"),
            (tmp, f"{tmp}: is a directory"),
            (empty, "empty.clf: empty file: not a bag, CARMEN log, Simbad CSV or wire file"),
            (cut, "cut.bag: truncated or corrupt bag")]


@pytest.mark.parametrize("mode", [["--serial"], []], ids=["serial", "local"])
def test_a_bad_input_stops_with_one_line(mode, tmp_path):
    for path, message in bad_inputs(tmp_path):
        r = run("map", str(path), *mode, "--no-progress", "--out", str(tmp_path / "out"), timeout=120)
        last = r.stderr.strip().splitlines()[-1]
        assert r.returncode == 2, r.stderr
        assert last.startswith("stormslam: ") and message in last, r.stderr
        assert "\tat " not in r.stderr and "Traceback" not in r.stderr, r.stderr
        assert not (tmp_path / "out" / "map.pgm").exists()


def test_with_registry_credentials_the_gateway_is_served_and_the_outputs_are_the_same(tmp_path):
    # the gateway registers with the digest ACL, the spout serves only records made with it
    secret = "e2e-only-s3cret"  # test fixture: a throwaway password
    local = run("map", "data/aces_300.clf", "--no-progress", "--out", str(tmp_path / "local"), timeout=300,
                STORMSLAM_ZK_DIGEST=f"stormslam:{secret}")
    assert local.returncode == 0, local.stdout + local.stderr
    assert "only records made with the registry's credentials (user stormslam) count" in local.stdout + local.stderr
    serial = run("map", "data/aces_300.clf", "--serial", "--no-progress", "--out", str(tmp_path / "serial"),
                 timeout=300)
    assert serial.returncode == 0, serial.stdout + serial.stderr
    for name in ("trajectory.tum", "map.pgm"):
        assert (tmp_path / "local" / name).read_bytes() == (tmp_path / "serial" / name).read_bytes(), name
    for output in (local.stdout, local.stderr, *(p.read_bytes().decode("latin-1") for p in (tmp_path / "local").iterdir())):
        assert secret not in output


JUMP = 150  # the first reading (sequence) whose odometry lies 1e7 m away: outside maxMapExtent


def teleported(path: Path, keep: int | None = None) -> int:
    """data/aces_300.clf with the odometry of every reading from JUMP on 1e7 m further in y (the
    ODOM lines after reading JUMP-1 and the FLASER lines' poses and odometry), or its first
    `keep` readings; returns the number of readings written."""
    out, readings = [], 0
    for line in (ROOT / "data" / "aces_300.clf").read_text().splitlines():
        fields = line.split()
        if fields and fields[0] == "FLASER":
            if readings == keep:
                break
            n = int(fields[1])
            if readings >= JUMP:
                for k in (2 + n + 1, 2 + n + 4):  # y, odom_y
                    fields[k] = f"{float(fields[k]) + 1e7:.6f}"
            readings += 1
            line = " ".join(fields)
        elif fields and fields[0] == "ODOM" and readings >= JUMP:
            fields[2] = f"{float(fields[2]) + 1e7:.6f}"
            line = " ".join(fields)
        out.append(line + "\n")
    path.write_text("".join(out))
    return readings


@pytest.fixture(scope="module")
def refused_run(tmp_path_factory):
    """The local topology maps a log whose robot teleports 1e7 m at reading JUMP (lossless):
    the cloud refuses every reading from there on. --step-timeout 30 gives the gateway --timeout
    120 (4 step timeouts), far longer than the run needs."""
    tmp = tmp_path_factory.mktemp("refused")
    clf = tmp / "teleport.clf"
    n = teleported(clf)
    r = run("map", str(clf), "--step-timeout", "30", "--no-progress", "--out", str(tmp / "out"), timeout=600)
    return r, tmp / "out", n


def test_readings_outside_the_map_extent_are_refused_and_the_run_ends_partial_at_once(refused_run):
    r, out, n = refused_run
    assert r.returncode == 1, r.stdout + r.stderr
    run_json = json.loads((out / "run.json").read_text())
    assert set(run_json["refused"]) == {"map_extent"}, run_json
    refused = run_json["refused"]["map_extent"]
    assert (refused["count"], refused["first"]) == (n - JUMP, JUMP)
    detail = refused["detail"]
    assert detail and (run_json["sent"], run_json["answered"], run_json["dropped"]) == (n, JUMP, 0)
    assert run_json["partial"] and run_json["reason"] == f"{n - JUMP} scans refused by the cloud (map_extent: {detail})"
    console = (r.stdout + r.stderr).splitlines()
    assert [line for line in console if "cloud refused scan" in line] == [
        f"stormslam: warning: cloud refused scan {JUMP} (map_extent): {detail}"], r.stderr
    assert (f"stormslam: warning: the cloud refused {n - JUMP} scans: map_extent {n - JUMP} (the first: scan "
            f"{JUMP}); they have no pose in the outputs") in console, r.stderr
    # the last refusals ended the run: it did not wait for the gateway's --timeout (120 s)
    assert run_json["elapsed_s"] < 120
    assert len((out / "trajectory.tum").read_text().splitlines()) == JUMP


def test_a_run_with_refused_readings_maps_the_others_as_the_serial_core_maps_them(refused_run, tmp_path):
    r, out, _ = refused_run
    assert r.returncode == 1, r.stdout + r.stderr
    before = tmp_path / "before.clf"
    assert teleported(before, keep=JUMP) == JUMP
    serial = run("map", str(before), "--serial", "--no-progress", "--out", str(tmp_path / "serial"), timeout=300)
    assert serial.returncode == 0, serial.stdout + serial.stderr
    for name in ("trajectory.tum", "map.pgm"):
        assert (out / name).read_bytes() == (tmp_path / "serial" / name).read_bytes(), name


@pytest.mark.parametrize("mode", [["--serial"], ["--parallelism", "2"]], ids=["serial", "local"])
def test_a_warm_up_maps_the_input_once_first_and_leaves_the_run_as_it_was(mode, tmp_path):
    # --warm-up (benchmarks): the first mapping is a run of its own, dropped; what is written is
    # the second's alone, equal to a run without one
    runs = {}
    for name, extra in (("cold", []), ("warm", ["--warm-up"])):
        r = run("map", "data/aces_300.clf", *mode, *extra, "--particles", "10", "--no-progress",
                "--out", str(tmp_path / name), timeout=300)
        assert r.returncode == 0, r.stdout + r.stderr
        runs[name] = r
    assert "warming up" in runs["warm"].stderr and "warming up" not in runs["cold"].stderr
    for name in ("trajectory.tum", "map.pgm", "map.yaml", "config.yaml"):
        assert (tmp_path / "warm" / name).read_bytes() == (tmp_path / "cold" / name).read_bytes(), name
    # the same rows (per reading, or per processed one), each once: the warm-up's are not among them
    readings = [[row.split(",")[0] for row in (tmp_path / r / "timings.csv").read_text().splitlines()[1:]]
                for r in ("cold", "warm")]
    assert readings[0] == readings[1] and len(set(readings[1])) == len(readings[1]) > 20
