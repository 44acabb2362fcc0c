"""End to end across the modules: the Python gateway replays the shipped ACES bag into
the Storm topology (local mode: embedded ZooKeeper, Qpid broker and LocalCluster, launched by
`./stormslam map`), and the outputs equal the serial core's on the same readings, byte for
byte. This is the README's main job. The serial core maps the bag itself (the launcher has the
gateway convert it), and a bad input stops either mode with one line and exit status 2."""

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
