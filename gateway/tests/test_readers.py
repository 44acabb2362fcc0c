"""CARMEN and Simbad readers against the shared vectors of testdata/readers (also run by
slam-core's SharedReaderVectorsTest) and against the shipped logs."""

import json

import numpy as np
import pytest

from conftest import ACES_300, REPO
from stormslam_gateway.carmen import read_carmen, write_carmen
from stormslam_gateway.simbad import read_simbad
from stormslam_gateway.textlog import LogFormatError

VECTORS = REPO / "testdata" / "readers"
MANIFEST = json.loads((VECTORS / "vectors.json").read_text())["vectors"]
READERS = {"carmen": read_carmen, "simbad": read_simbad}


def fields(r) -> dict:
    return {"stamp": r.stamp, "odometry": list(r.odometry), "mounting": list(r.mounting),
            "angle_min": r.angle_min, "angle_increment": r.angle_increment,
            "range_min": r.range_min, "range_max": r.range_max, "beam_count": r.beam_count,
            "ranges_bits": r.ranges.view(np.uint32).tolist()}


@pytest.mark.parametrize("vector", MANIFEST, ids=lambda v: v["input"])
def test_shared_reader_vector(vector):
    path = VECTORS / vector["input"]
    read = READERS[vector["reader"]]
    if "error_line" in vector:
        with pytest.raises(LogFormatError) as e:
            read(path)
        assert f"{vector['input']}:{vector['error_line']}: " in str(e.value)
        return
    got = [fields(r) for r in read(path)]
    want = vector["readings"]
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert g.pop("mounting") == pytest.approx(w.pop("mounting"), abs=1e-12)
        assert g == w


def test_aces_300_wire_file_matches_the_committed_one(tmp_path):
    """testdata/readers/aces_300.bin holds aces_300.clf's readings as wire frames (session
    "aces_300"); slam-core's SharedReaderVectorsTest compares its CARMEN reader with it, so the
    two readers agree bit for bit on a real log."""
    from stormslam_gateway.wire import ScanFrame, write_scan_file
    out = tmp_path / "aces_300.bin"
    write_scan_file(out, [ScanFrame("aces_300", i, r) for i, r in enumerate(read_carmen(ACES_300))])
    assert out.read_bytes() == (VECTORS / "aces_300.bin").read_bytes()


def test_aces_300_has_336_readings_of_180_beams():
    readings = read_carmen(ACES_300)
    assert len(readings) == 336
    assert {r.beam_count for r in readings} == {180}
    assert readings[0].stamp == 70.2899 and readings[0].odometry == (-0.000602, 0.012727, -1.570796)


@pytest.mark.parametrize("message", ["auto", "FLASER", "ROBOTLASER1"])
def test_carmen_write_read_round_trip(tmp_path, message):
    readings = read_carmen(VECTORS / "flaser_360.clf") + read_carmen(VECTORS / "flaser_360.clf")
    out = tmp_path / "out.clf"
    used = write_carmen(out, readings, message)
    assert used == ("FLASER" if message == "auto" else message)
    back = read_carmen(out)
    assert len(back) == len(readings)
    for a, b in zip(readings, back):
        assert a.ranges.tobytes() == b.ranges.tobytes()
        assert (a.stamp, a.odometry, a.range_max) == (b.stamp, b.odometry, b.range_max)
        assert b.angle_min == pytest.approx(a.angle_min, abs=1e-12)
        assert b.angle_increment == pytest.approx(a.angle_increment, abs=1e-12)
