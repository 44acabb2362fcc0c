"""Output files: map_server trinary map, TUM trajectory, timings.csv."""

import math
import zlib

import numpy as np

from stormslam_gateway.outputs import write_map, write_timings, write_tum
from stormslam_gateway.wire import MapReply


def test_map_is_trinary_with_the_highest_row_first(tmp_path):
    # row 0 (bottom): unknown, free; row 1 (top): occupied, 50 % (unknown)
    m = MapReply("s", 1, 2, 2, 0.00001, -1.5, 2.0, np.array([-1, 0, 100, 50], dtype=np.int8))
    assert write_map(tmp_path, m)
    assert (tmp_path / "map.pgm").read_bytes() == b"P5\n2 2\n255\n" + bytes([0, 205, 205, 254])
    yaml = (tmp_path / "map.yaml").read_text()
    assert "resolution: 0.00001\n" in yaml and "origin: [-1.5, 2.0, 0.0]\n" in yaml
    assert "occupied_thresh: 0.65\nfree_thresh: 0.196\n" in yaml and "negate: 0\n" in yaml
    png = (tmp_path / "map.png").read_bytes()
    idat = png[png.index(b"IDAT") + 4:png.index(b"IEND") - 8]
    assert zlib.decompress(idat) == bytes([0, 0, 205, 0, 205, 254])


def test_empty_map_is_not_written(tmp_path):
    assert not write_map(tmp_path, MapReply("s", 1, 0, 0, 0.1, 0.0, 0.0, np.zeros(0, dtype=np.int8)))
    assert not (tmp_path / "map.pgm").exists()


def test_tum_lines_match_the_serial_writer(tmp_path):
    write_tum(tmp_path / "t.tum", [1.5, 2.0], [(1.0, -0.0, math.pi / 2), (0.0, 2.0, 0.0)])
    lines = (tmp_path / "t.tum").read_text().splitlines()
    assert lines[0] == "1.500000 1.0000000000 0.0000000000 0 0 0 0.7071067812 0.7071067812"
    assert lines[1] == "2.000000 0.0000000000 2.0000000000 0 0 0 0.0000000000 1.0000000000"


def test_timings_columns_follow_the_traces(tmp_path):
    write_timings(tmp_path / "t.csv", [
        {"sequence": 0, "stamp": 1.0, "latency_ms": 5.0, "trace": {"total_ms": 2.0}},
        {"sequence": 2, "stamp": 3.0, "latency_ms": 6.25, "map_bytes": 1234,
         "trace": {"total_ms": 1.0, "neff": 30.0}}])
    assert (tmp_path / "t.csv").read_text().splitlines() == [
        "reading,stamp,latency_ms,map_bytes,total_ms,neff", "0,1.000000,5.000,,2.000,",
        "2,3.000000,6.250,1234,1.000,30.000"]
