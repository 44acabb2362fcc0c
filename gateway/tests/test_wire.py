"""Wire codec: round trips and refusals (the golden vectors are in test_wire_vectors.py)."""

import math

import numpy as np
import pytest

from stormslam_gateway import wire
from stormslam_gateway.reading import LaserReading
from stormslam_gateway.wire import ErrorKind, WireFormatError


def reading(ranges, **kw) -> LaserReading:
    fields = dict(stamp=1.25, odometry=(1.0, -2.0, 0.5), mounting=(0.2, 0.0, math.pi),
                  angle_min=-1.0, angle_increment=0.01, range_min=0.0, range_max=30.0)
    fields.update(kw)
    return LaserReading(ranges=np.asarray(ranges, dtype=np.float32), **fields)


def test_scan_round_trip_keeps_every_bit():
    r = reading([np.nan, np.inf, -np.inf, -0.0, 1e-45, 3.5])
    back = wire.decode(wire.encode(wire.ScanFrame("sess", 9, r)))
    assert isinstance(back, wire.ScanFrame)
    assert (back.session, back.sequence) == ("sess", 9)
    assert back.reading.same_as(r)


def test_pose_and_map_round_trip():
    p = wire.PoseReply("s", 3, 4, (1.0, 2.0, -0.5), tuple(float(i) for i in range(9)),
                       (("compute", 1.5), ("io", 0.25)))
    q = wire.decode(wire.encode(p))
    assert (q.session, q.step, q.sequence, q.pose, q.covariance, q.timings) == \
        (p.session, p.step, p.sequence, p.pose, p.covariance, p.timings)
    m = wire.MapReply("s", 5, 3, 2, 0.05, -1.0, 2.0, np.array([-1, 0, 100, 0, -1, 100], dtype=np.int8))
    n = wire.decode(wire.encode(m))
    assert (n.width, n.height, n.resolution, n.origin_x, n.origin_y) == (3, 2, 0.05, -1.0, 2.0)
    assert n.cells.tolist() == m.cells.tolist()


def test_frame_layout_is_little_endian_with_header():
    data = wire.encode(wire.ScanFrame("ab", 1, reading([1.0])))
    assert data[:4] == b"SSLM" and data[4:6] == b"\x01\x00" and data[6:8] == b"\x01\x00"
    assert int.from_bytes(data[8:12], "little") == len(data) - 12
    assert data[12:15] == b"\x02ab"


@pytest.mark.parametrize("kw,kind", [
    (dict(stamp=math.nan), ErrorKind.INVALID_VALUE),
    (dict(angle_increment=0.0), ErrorKind.INVALID_VALUE),
    (dict(range_min=-1.0), ErrorKind.INVALID_VALUE),
    (dict(range_max=math.inf), ErrorKind.INVALID_VALUE),
])
def test_invalid_scans_are_refused_before_encoding(kw, kind):
    with pytest.raises(WireFormatError) as e:
        wire.ScanFrame("s", 0, reading([1.0], **kw))
    assert e.value.kind is kind


def test_too_many_beams_and_long_session_are_oversized():
    with pytest.raises(WireFormatError) as e:
        wire.ScanFrame("s", 0, reading(np.ones(wire.MAX_BEAMS + 1)))
    assert e.value.kind is ErrorKind.OVERSIZED
    with pytest.raises(WireFormatError) as e:
        wire.ScanFrame("é" * 33, 0, reading([1.0]))
    assert e.value.kind is ErrorKind.OVERSIZED


def test_every_truncation_of_a_frame_is_refused():
    data = wire.encode(wire.PoseReply("s", 1, 2, (0.0, 0.0, 0.0), (0.0,) * 9, (("a", 1.0),)))
    for cut in range(len(data)):
        with pytest.raises(WireFormatError) as e:
            wire.decode(data[:cut])
        assert e.value.kind is ErrorKind.TRUNCATED


def test_scan_file_round_trip(tmp_path):
    frames = [wire.ScanFrame("s", i, reading([float(i), 2.0])) for i in range(3)]
    path = tmp_path / "scans.bin"
    wire.write_scan_file(path, frames)
    back = wire.read_scan_file(path)
    assert [f.sequence for f in back] == [0, 1, 2]
    assert all(a.reading.same_as(b.reading) for a, b in zip(frames, back))


def test_trajectory_round_trip_keeps_every_bit():
    t = wire.TrajectoryReply.of("s", 9, [(0, (1.0, -0.0, math.pi)), (4, (5e-324, 2.0, -math.pi)),
                                         (wire.MAX_COUNTER, (0.0, 0.0, 0.0))])
    data = wire.encode(t)
    assert len(data) == wire.HEADER_SIZE + 2 + 12 + 3 * 32
    back = wire.decode(data)
    assert isinstance(back, wire.TrajectoryReply) and (back.session, back.step) == ("s", 9)
    assert back.sequences.tolist() == [0, 4, wire.MAX_COUNTER]
    assert back.poses.tobytes() == t.poses.tobytes()
    assert list(back.items())[1] == (4, (5e-324, 2.0, -math.pi))
    assert len(wire.decode(wire.encode(wire.TrajectoryReply.of("s", 0, []))).sequences) == 0


@pytest.mark.parametrize("entries,kind", [
    ([(1, (0.0, 0.0, 0.0)), (1, (0.0, 0.0, 0.0))], ErrorKind.INVALID_VALUE),
    ([(2, (0.0, 0.0, 0.0)), (1, (0.0, 0.0, 0.0))], ErrorKind.INVALID_VALUE),
    ([(2**63, (0.0, 0.0, 0.0))], ErrorKind.INVALID_VALUE),
    ([(0, (0.0, math.inf, 0.0))], ErrorKind.INVALID_VALUE),
    ([(0, (0.0, 0.0, math.nan))], ErrorKind.INVALID_VALUE),
])
def test_invalid_trajectories_are_refused_before_encoding(entries, kind):
    with pytest.raises(WireFormatError) as e:
        wire.TrajectoryReply.of("s", 0, entries)
    assert e.value.kind is kind


def test_too_long_trajectory_is_oversized():
    n = wire.MAX_TRAJECTORY_POSES + 1
    with pytest.raises(WireFormatError) as e:
        wire.TrajectoryReply("s", 0, np.arange(n, dtype=np.uint64), np.zeros((n, 3)))
    assert e.value.kind is ErrorKind.OVERSIZED


DETAIL = "odometry (-0.136864, 1.00000e+07) lies outside the map's extent (maxMapExtent 2000.00 m: …)"


def test_scan_refusal_round_trip_in_a_version_2_frame_of_type_6():
    r = wire.ScanRefusal("s", 150, wire.RefusalReason.MAP_EXTENT, DETAIL)
    data = wire.encode(r)
    assert data[4:6] == b"\x02\x00" and data[6:8] == b"\x06\x00"
    assert data[12:14 + 8 + 1] == b"\x01s" + (150).to_bytes(8, "little") + b"\x02"
    assert wire.decode(data) == r
    beams = wire.ScanRefusal("s", wire.MAX_COUNTER, wire.RefusalReason.BEAM_COUNT, "θ")
    assert wire.decode(wire.encode(beams)) == beams and wire.encode(beams)[22] == 1


@pytest.mark.parametrize("sequence,reason,detail", [
    (2**63, wire.RefusalReason.MAP_EXTENT, DETAIL),
    (-1, wire.RefusalReason.MAP_EXTENT, DETAIL),
    (1, 2, DETAIL),  # the wire code, not a reason
    (1, "map_extent", DETAIL),
    (1, wire.RefusalReason.MAP_EXTENT, ""),
    (1, wire.RefusalReason.MAP_EXTENT, "outside\nstormslam: warning: forged"),
    (1, wire.RefusalReason.MAP_EXTENT, "\x1b[2Joutside"),
    (1, wire.RefusalReason.MAP_EXTENT, "outside\x00"),
    (1, wire.RefusalReason.MAP_EXTENT, "outside\x7f"),
    (1, wire.RefusalReason.MAP_EXTENT, "outside\x9b2J"),  # C1 CSI
    (1, wire.RefusalReason.MAP_EXTENT, "\t"),
])
def test_invalid_refusals_are_refused_before_encoding(sequence, reason, detail):
    with pytest.raises(WireFormatError) as e:
        wire.ScanRefusal("s", sequence, reason, detail)
    assert e.value.kind is ErrorKind.INVALID_VALUE


def test_a_refusal_detail_over_255_bytes_is_oversized():
    assert wire.ScanRefusal("s", 0, wire.RefusalReason.BEAM_COUNT, "é" * 127 + "x").detail
    with pytest.raises(WireFormatError) as e:
        wire.ScanRefusal("s", 0, wire.RefusalReason.BEAM_COUNT, "é" * 128)
    assert e.value.kind is ErrorKind.OVERSIZED


def test_every_truncation_of_a_refusal_is_refused_as_truncated():
    data = wire.encode(wire.ScanRefusal("s", 3, wire.RefusalReason.BEAM_COUNT, "360 beams"))
    for cut in range(len(data)):
        with pytest.raises(WireFormatError) as e:
            wire.decode(data[:cut])
        assert e.value.kind is ErrorKind.TRUNCATED
