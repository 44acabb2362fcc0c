"""Writes the golden wire-format vectors (*.bin) and their manifest vectors.json.

Run from the repository root with the project venv:  .venv/bin/python testdata/wire/generate.py
The outputs are committed; the Python tests (gateway/tests/test_wire_vectors.py) and the Java
tests (slam-core WireGoldenVectorsTest) both check them. Regenerating must not change them
unless the format changes (then bump the version in docs/wire-format.md).

Manifest entries: {"file", "description", "valid": true, "type": scan|pose_reply|map_reply|
map_changes|map_ack|scan_refusal|trajectory_reply|scan_file, "message" (or "frames" for scan_file): decoded
fields, and "legacy": true for a version-1 map reply, which decodes but re-encodes in the
version-2 layout} or {"file", "description", "valid": false, "type", "error": kind}. Doubles are JSON numbers (shortest round-trip form);
float32 ranges are given as their IEEE-754 bit patterns ("ranges_bits") so NaN/inf and
exact bits compare without ambiguity. A scan refusal's "reason" is its name (beam_count,
map_extent, scan_rate), not its wire code.
"""

import json
import math
import struct
from pathlib import Path

import numpy as np

from stormslam_gateway import wire
from stormslam_gateway.reading import LaserReading

HERE = Path(__file__).resolve().parent


def scan(session, sequence, stamp, odom, mount, amin, ainc, rmin, rmax, ranges):
    r = LaserReading(stamp, odom, mount, amin, ainc, rmin, rmax, np.array(ranges, dtype=np.float32))
    return wire.ScanFrame(session, sequence, r)


def scan_fields(f: wire.ScanFrame) -> dict:
    r = f.reading
    return {"session": f.session, "sequence": f.sequence, "stamp": r.stamp,
            "odometry": list(r.odometry), "mounting": list(r.mounting),
            "angle_min": r.angle_min, "angle_increment": r.angle_increment,
            "range_min": r.range_min, "range_max": r.range_max, "beam_count": r.beam_count,
            "ranges_bits": r.ranges.view(np.uint32).tolist()}


def pose_fields(p: wire.PoseReply) -> dict:
    return {"session": p.session, "step": p.step, "sequence": p.sequence, "pose": list(p.pose),
            "covariance": list(p.covariance),
            "timings": [{"name": n, "ms": ms} for n, ms in p.timings]}


def map_fields(m: wire.MapReply) -> dict:
    return {"session": m.session, "step": m.step, "width": m.width, "height": m.height,
            "resolution": m.resolution, "origin_x": m.origin_x, "origin_y": m.origin_y,
            "cells": m.cells.tolist()}


def changes_fields(c: wire.MapChanges) -> dict:
    return {"session": c.session, "step": c.step, "base_step": c.base_step, "width": c.width,
            "height": c.height, "resolution": c.resolution, "origin_x": c.origin_x,
            "origin_y": c.origin_y, "base_column": c.base_column, "base_row": c.base_row,
            "patches": [{"column": p.column, "row": p.row, "width": p.width, "height": p.height,
                         "cells": p.cells.tolist()} for p in c.patches]}


def ack_fields(a: wire.MapAck) -> dict:
    return {"session": a.session, "step": a.step, "whole_requested": a.whole_requested}


def refusal_fields(r: wire.ScanRefusal) -> dict:
    return {"session": r.session, "sequence": r.sequence, "reason": r.reason.value, "detail": r.detail}


def patch(column, row, w, h, cells):
    return wire.MapPatch(column, row, w, h, np.array(cells, dtype=np.int8))


def trajectory_fields(t: wire.TrajectoryReply) -> dict:
    return {"session": t.session, "step": t.step, "settled": t.settled,
            "sequences": t.sequences.tolist(), "poses": t.poses.tolist()}


def header(kind: int, body: bytes, magic=wire.MAGIC, version=wire.VERSION_1, length=None) -> bytes:
    return struct.pack("<4sHHI", magic, version, kind, len(body) if length is None else length) + body


def name(raw: bytes) -> bytes:
    return bytes([len(raw)]) + raw


def raw_scan_body(session=b"s", seq=1, stamp=1.0, odom=(0, 0, 0), mount=(0, 0, 0), amin=-1.0,
                  ainc=0.5, rmin=0.0, rmax=10.0, n=None, ranges=(1.0, 2.0, 3.0, 4.0, 5.0)):
    n = len(ranges) if n is None else n
    return (name(session) + struct.pack("<Qd3d3d4dI", seq, stamp, *odom, *mount, amin, ainc, rmin,
                                        rmax, n)
            + struct.pack(f"<{len(ranges)}f", *ranges))


def raw_pose_body(session=b"s", timings=((b"compute", 1.5),), count=None, extra=b""):
    body = name(session) + struct.pack("<QQ3d9dH", 3, 7, 1.0, 2.0, 0.5, *([0.0] * 9),
                                       len(timings) if count is None else count)
    for n, ms in timings:
        body += name(n) + struct.pack("<d", ms)
    return body + extra


def raw_map_body(session=b"s", w=2, h=2, res=0.05, cells=(-1, 0, 100, 0)):
    """A version-1 map reply body."""
    return name(session) + struct.pack("<QIIddd", 1, w, h, res, 0.0, 0.0) + struct.pack(f"<{len(cells)}b", *cells)


def v1_map_frame(m: wire.MapReply) -> bytes:
    """A map reply as version 1 wrote it: no form byte."""
    body = (name(m.session.encode()) + struct.pack("<QIIddd", m.step, m.width, m.height,
                                                    m.resolution, m.origin_x, m.origin_y)
            + m.cells.tobytes())
    return header(3, body, version=1)


def raw_changes_body(session=b"s", step=5, base_step=4, w=4, h=3, form=1,
                     patches=((1, 1, 2, 1, (0, 100)),), count=None, extra=b""):
    """A version-2 map reply body of the changes form."""
    body = (name(session) + struct.pack("<QIIdddB", step, w, h, 0.05, 0.0, 0.0, form)
            + struct.pack("<QiiI", base_step, 0, 0, len(patches) if count is None else count))
    for column, row, pw, ph, cells in patches:
        body += struct.pack("<IIHH", column, row, pw, ph) + struct.pack(f"<{len(cells)}b", *cells)
    return body + extra


def raw_ack_body(session=b"s", step=5, flag=0, extra=b""):
    return name(session) + struct.pack("<QB", step, flag) + extra


def raw_refusal_body(session=b"s", seq=150, reason=2, detail=b"odometry outside the map's extent",
                     extra=b""):
    return name(session) + struct.pack("<QB", seq, reason) + name(detail) + extra


def raw_trajectory_body(session=b"s", step=4, n=None,
                        entries=((0, 1.0, 2.0, 0.5), (1, 1.5, 2.0, 0.25)), extra=b""):
    n = len(entries) if n is None else n
    return (name(session) + struct.pack("<QI", step, n)
            + b"".join(struct.pack("<Q3d", *e) for e in entries) + extra)


def main() -> None:
    entries = []

    def valid(file, description, kind, msg, data=None):
        legacy = data is not None
        data = wire.encode(msg) if data is None else data
        (HERE / file).write_bytes(data)
        fields = {"scan": scan_fields, "pose_reply": pose_fields, "map_reply": map_fields,
                  "map_changes": changes_fields, "map_ack": ack_fields,
                  "scan_refusal": refusal_fields, "trajectory_reply": trajectory_fields}[kind](msg)
        entries.append({"file": file, "description": description, "valid": True, "type": kind,
                        "message": fields, **({"legacy": True} if legacy else {})})

    def invalid(file, description, kind, data, error):
        (HERE / file).write_bytes(data)
        entries.append({"file": file, "description": description, "valid": False, "type": kind,
                        "error": error.value})

    basic = scan("aces-0001", 0, 70.2899, (-0.000602, 0.012727, -1.570796), (0.1, 0.0, 0.0),
                 -math.pi / 2, math.pi / 180, 0.0, 50.0, [46.56, 47.31, 12.51, 14.71, 50.0])
    valid("scan_basic.bin", "a small ACES-like scan with a laser 10 cm ahead", "scan", basic)
    special = scan("Zürich-ü→λ", wire.MAX_COUNTER, -12.5, (1e-05, -3.25, 3.141592653589793),
                   (0.0, 0.0, math.pi), math.pi / 2, -math.pi / 360, 0.1, 30.0,
                   [float("nan"), float("inf"), float("-inf"), -1.0, 0.0, 1e-45,
                    3.4028234663852886e38, 29.999])
    valid("scan_special.bin",
          "multi-byte UTF-8 session, largest sequence, upside-down laser (negative increment), "
          "NaN/inf/negative/subnormal ranges kept raw", "scan", special)
    many = scan("max-beams", 42, 1.0, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), -math.pi, 2 * math.pi / 8192,
                0.0, 80.0, (np.arange(8192, dtype=np.float32) % 800) / np.float32(10))
    valid("scan_max_beams.bin", "8192 beams, the largest scan allowed", "scan", many)
    pose = wire.PoseReply("aces-0001", 17, 123, (1.5, -2.25, 0.785398),
                          (0.01, 0.001, 0.0, 0.001, 0.02, 0.0, 0.0, 0.0, 0.003),
                          (("compute", 12.5), ("io", 0.75), ("résampling", 3.0)))
    valid("pose_reply.bin", "a pose reply with covariance and three timings", "pose_reply", pose)
    valid("pose_reply_no_timings.bin", "a pose reply with an empty timing trace", "pose_reply",
          wire.PoseReply("s", 0, 0, (0.0, 0.0, 0.0), (0.0,) * 9, ()))
    small_map = wire.MapReply("aces-0001", 17, 4, 3, 0.05, -1.25, 2.5,
                              np.array([-1, -1, 0, 0, 0, 100, 100, 50, -1, 0, 100, 0], dtype=np.int8))
    empty_map = wire.MapReply("s", 0, 0, 0, 0.1, 0.0, 0.0, np.zeros(0, dtype=np.int8))
    valid("map_reply.bin", "version 1: a 4x3 map with unknown, free, occupied and a probability",
          "map_reply", small_map, v1_map_frame(small_map))
    valid("map_reply_empty.bin", "version 1: a 0x0 map", "map_reply", empty_map, v1_map_frame(empty_map))
    valid("map_reply_v2.bin", "version 2, whole: the 4x3 map of map_reply.bin", "map_reply", small_map)
    valid("map_reply_v2_empty.bin", "version 2, whole: a 0x0 map", "map_reply", empty_map)
    valid("map_changes.bin",
          "version 2, changes: step 19 on the map of step 17, grown by one column on the left and one "
          "row on top; two patches", "map_changes",
          wire.MapChanges("aces-0001", 19, 17, 5, 4, 0.05, -1.3, 2.5, 1, 0, (
              patch(0, 0, 1, 4, [0, 0, 100, -1]), patch(3, 2, 2, 2, [100, 0, 50, 100]))))
    valid("map_changes_none.bin", "version 2, changes: nothing changed, the base moved by (-2, 3)",
          "map_changes", wire.MapChanges("s", 2, 1, 4, 3, 0.05, 0.1, -0.15, -2, 3, ()))
    valid("map_ack.bin", "version 2: the gateway holds the map of step 19", "map_ack",
          wire.MapAck("aces-0001", 19))
    valid("map_ack_whole.bin", "version 2: the gateway asks for a whole map (largest step)", "map_ack",
          wire.MapAck("s", wire.MAX_COUNTER, whole_requested=True))
    valid("scan_refusal_map_extent.bin",
          "version 2: scan 150 refused, its odometry outside the map's extent (a teleport of 1e7 m)",
          "scan_refusal",
          wire.ScanRefusal("aces-0001", 150, wire.RefusalReason.MAP_EXTENT,
                           "odometry (-0.136864, 1.00000e+07) lies outside the map's extent (maxMapExtent "
                           "2000.00 m: x -2000.00 .. 2000.00, y -2000.00 .. 2000.00)"))
    valid("scan_refusal_beam_count.bin",
          "version 2: a scan refused for its beam count (largest sequence, multi-byte UTF-8 in the detail)",
          "scan_refusal",
          wire.ScanRefusal("Zürich-ü→λ", wire.MAX_COUNTER, wire.RefusalReason.BEAM_COUNT,
                           "361 beams, the session's first scan had 360 (θ −1.5708 … 1.5708 rad)"))
    valid("scan_refusal_scan_rate.bin", "version 2: a scan refused for the session's scan rate",
          "scan_refusal",
          wire.ScanRefusal("aces-0001", 5000, wire.RefusalReason.SCAN_RATE,
                           "the session sends more than 2000 scans a second (the topology's --max-scan-rate)"))
    longest = "≥" * 85  # 255 bytes: 85 three-byte characters
    valid("scan_refusal_longest_detail.bin", "version 2: a refusal detail of 255 bytes, the longest allowed",
          "scan_refusal", wire.ScanRefusal("s", 0, wire.RefusalReason.MAP_EXTENT, longest))
    valid("trajectory_reply.bin",
          "a trajectory of five poses: a gap in the sequences, the largest sequence, -0.0 and an "
          "angle of exactly pi", "trajectory_reply",
          wire.TrajectoryReply.of("aces-0001", 17, [
              (0, (-0.000602, 0.012727, -1.570796)), (1, (0.1, -0.0, -1.5707963267948966)),
              (2, (0.123456789012345, 1e-05, 3.141592653589793)), (40, (-7.25, 12.5, 0.0)),
              (wire.MAX_COUNTER, (1e300, -1e-300, -3.141592653589793))]))
    valid("trajectory_reply_empty.bin", "a trajectory without poses", "trajectory_reply",
          wire.TrajectoryReply.of("s", 0, []))
    valid("trajectory_reply_settled.bin", "version 2: a settled trajectory (type 7) of two poses",
          "trajectory_reply",
          wire.TrajectoryReply.of("aces-0001", 17, [(0, (0.5, -0.25, 1.0)), (3, (1.5, 0.75, -2.0))],
                                  settled=True))

    frames = [basic, special, scan("aces-0001", 1, 70.4104, (0.0, 0.0, 0.0), (0.1, 0.0, 0.0),
                                   -math.pi / 2, math.pi / 180, 0.0, 50.0, [1.0, 2.0])]
    (HERE / "scan_file.bin").write_bytes(b"".join(wire.encode(f) for f in frames))
    entries.append({"file": "scan_file.bin", "description": "a scan file: three scan frames",
                    "valid": True, "type": "scan_file", "frames": [scan_fields(f) for f in frames]})

    good = header(1, raw_scan_body())
    E = wire.ErrorKind
    invalid("bad_truncated_header.bin", "5 bytes, shorter than a header", "scan", good[:5], E.TRUNCATED)
    invalid("bad_truncated_body.bin", "a scan frame cut 3 bytes short", "scan", good[:-3], E.TRUNCATED)
    invalid("bad_magic.bin", "magic SSLX", "scan", header(1, raw_scan_body(), magic=b"SSLX"), E.BAD_MAGIC)
    invalid("bad_version.bin", "version 3", "scan", header(1, raw_scan_body(), version=3), E.UNKNOWN_VERSION)
    invalid("bad_version_zero.bin", "version 0", "scan", header(1, raw_scan_body(), version=0),
            E.UNKNOWN_VERSION)
    invalid("bad_type.bin", "message type 9", "scan", header(9, raw_scan_body()), E.UNKNOWN_TYPE)
    invalid("bad_oversized_frame.bin", "a header declaring a body of 80 MiB (only the header is present)",
            "scan", header(1, b"", length=wire.MAX_FRAME_BYTES), E.OVERSIZED)
    invalid("bad_oversized_beams.bin", "beam count 8193", "scan",
            header(1, raw_scan_body(n=8193, ranges=[1.0] * 8193)), E.OVERSIZED)
    invalid("bad_oversized_session.bin", "a 65-byte session id", "scan",
            header(1, raw_scan_body(session=b"x" * 65)), E.OVERSIZED)
    invalid("bad_beam_count.bin", "beam count 6 with 5 ranges", "scan",
            header(1, raw_scan_body(n=6)), E.INCONSISTENT_BEAM_COUNT)
    invalid("bad_beam_count_short.bin", "beam count 4 with 5 ranges", "scan",
            header(1, raw_scan_body(n=4)), E.INCONSISTENT_BEAM_COUNT)
    invalid("bad_utf8.bin", "session bytes ff fe", "scan", header(1, raw_scan_body(session=b"\xff\xfe")),
            E.BAD_UTF8)
    invalid("bad_trailing_frame.bin", "one byte after a valid frame", "scan", good + b"\x00", E.TRAILING_BYTES)
    invalid("bad_nan_stamp.bin", "stamp NaN", "scan", header(1, raw_scan_body(stamp=float("nan"))),
            E.INVALID_VALUE)
    invalid("bad_inf_odometry.bin", "odometry x +inf", "scan",
            header(1, raw_scan_body(odom=(float("inf"), 0, 0))), E.INVALID_VALUE)
    invalid("bad_zero_increment.bin", "angle_increment 0", "scan", header(1, raw_scan_body(ainc=0.0)),
            E.INVALID_VALUE)
    invalid("bad_range_limits.bin", "range_max below range_min", "scan",
            header(1, raw_scan_body(rmin=5.0, rmax=4.0)), E.INVALID_VALUE)
    invalid("bad_zero_beams.bin", "beam count 0", "scan", header(1, raw_scan_body(ranges=())), E.INVALID_VALUE)
    invalid("bad_empty_session.bin", "an empty session id", "scan", header(1, raw_scan_body(session=b"")),
            E.INVALID_VALUE)
    invalid("bad_sequence.bin", "sequence 2^63", "scan", header(1, raw_scan_body(seq=2**63)), E.INVALID_VALUE)
    invalid("bad_short_scan_body.bin", "a scan body that ends inside its fixed fields", "scan",
            header(1, raw_scan_body()[:40]), E.TRUNCATED)
    invalid("bad_pose_trailing.bin", "two bytes after the timing trace", "pose_reply",
            header(2, raw_pose_body(extra=b"\x00\x00")), E.TRAILING_BYTES)
    invalid("bad_pose_timing_count.bin", "timing count 2 with one timing", "pose_reply",
            header(2, raw_pose_body(count=2)), E.TRUNCATED)
    invalid("bad_pose_too_many_timings.bin", "timing count 65", "pose_reply",
            header(2, raw_pose_body(count=65)), E.OVERSIZED)
    invalid("bad_pose_nan_timing.bin", "a NaN timing", "pose_reply",
            header(2, raw_pose_body(timings=((b"compute", float("nan")),))), E.INVALID_VALUE)
    invalid("bad_map_cell_count.bin", "a 2x2 map with 3 cells", "map_reply",
            header(3, raw_map_body(cells=(-1, 0, 100))), E.INCONSISTENT_CELL_COUNT)
    invalid("bad_map_oversized.bin", "a 16384x4097 map (over 64 Mi cells)", "map_reply",
            header(3, raw_map_body(w=16384, h=4097, cells=())), E.OVERSIZED)
    invalid("bad_map_cell_value.bin", "a cell of 101", "map_reply",
            header(3, raw_map_body(cells=(-1, 0, 100, 101))), E.INVALID_VALUE)
    invalid("bad_map_resolution.bin", "resolution 0", "map_reply", header(3, raw_map_body(res=0.0)),
            E.INVALID_VALUE)
    invalid("bad_map_v2_cell_count.bin", "version 2, whole: a 2x2 map with 3 cells", "map_reply",
            header(3, name(b"s") + struct.pack("<QIIdddB3b", 1, 2, 2, 0.05, 0.0, 0.0, 0, -1, 0, 100),
                   version=2),
            E.INCONSISTENT_CELL_COUNT)
    invalid("bad_map_form.bin", "version 2: map form 2", "map_reply",
            header(3, raw_changes_body(form=2), version=2), E.INVALID_VALUE)
    invalid("bad_map_changes_outside.bin", "a patch reaching past the right edge", "map_changes",
            header(3, raw_changes_body(patches=((3, 0, 2, 1, (0, 0)),)), version=2), E.INVALID_VALUE)
    invalid("bad_map_changes_base_step.bin", "base step equal to the step", "map_changes",
            header(3, raw_changes_body(base_step=5), version=2), E.INVALID_VALUE)
    invalid("bad_map_changes_empty_patch.bin", "a patch of 0x1 cells", "map_changes",
            header(3, raw_changes_body(patches=((0, 0, 0, 1, ()),)), version=2), E.INVALID_VALUE)
    invalid("bad_map_changes_cell_value.bin", "a patch cell of -2", "map_changes",
            header(3, raw_changes_body(patches=((0, 0, 1, 1, (-2,)),)), version=2), E.INVALID_VALUE)
    invalid("bad_map_changes_count.bin", "patch count 2 with one patch", "map_changes",
            header(3, raw_changes_body(count=2), version=2), E.TRUNCATED)
    invalid("bad_map_changes_short_patch.bin", "a patch whose cells end early", "map_changes",
            header(3, raw_changes_body()[:-1], version=2), E.TRUNCATED)
    invalid("bad_map_changes_trailing.bin", "a byte after the last patch", "map_changes",
            header(3, raw_changes_body(extra=b"\x00"), version=2), E.TRAILING_BYTES)
    invalid("bad_map_ack_version_1.bin", "a map ack (type 5) in a version-1 frame", "map_ack",
            header(5, raw_ack_body(), version=1), E.UNKNOWN_TYPE)
    invalid("bad_map_ack_flag.bin", "a map ack flag of 2", "map_ack",
            header(5, raw_ack_body(flag=2), version=2), E.INVALID_VALUE)
    invalid("bad_map_ack_trailing.bin", "a byte after the map ack", "map_ack",
            header(5, raw_ack_body(extra=b"\x00"), version=2), E.TRAILING_BYTES)
    invalid("bad_map_ack_step.bin", "map ack step 2^63", "map_ack",
            header(5, raw_ack_body(step=2**63), version=2), E.INVALID_VALUE)
    invalid("bad_trajectory_settled_version_1.bin", "a settled trajectory (type 7) in a version-1 frame",
            "trajectory_reply", header(7, raw_trajectory_body(), version=1), E.UNKNOWN_TYPE)
    invalid("bad_scan_refusal_version_1.bin", "a scan refusal (type 6) in a version-1 frame", "scan_refusal",
            header(6, raw_refusal_body(), version=1), E.UNKNOWN_TYPE)
    invalid("bad_scan_refusal_reason_0.bin", "refusal reason 0", "scan_refusal",
            header(6, raw_refusal_body(reason=0), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_reason_4.bin", "refusal reason 4", "scan_refusal",
            header(6, raw_refusal_body(reason=4), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_empty_detail.bin", "an empty refusal detail", "scan_refusal",
            header(6, raw_refusal_body(detail=b""), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_newline.bin", "a line feed in the refusal detail (a forged log line)",
            "scan_refusal",
            header(6, raw_refusal_body(detail=b"outside\nstormslam: warning: forged"), version=2),
            E.INVALID_VALUE)
    invalid("bad_scan_refusal_escape.bin", "an ESC [2J (clear the terminal) in the refusal detail",
            "scan_refusal", header(6, raw_refusal_body(detail=b"\x1b[2Joutside"), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_delete.bin", "a DEL (U+007F) in the refusal detail", "scan_refusal",
            header(6, raw_refusal_body(detail=b"outside\x7f"), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_csi.bin", "a C1 CSI (U+009B, a terminal's cursor control) in the refusal detail",
            "scan_refusal", header(6, raw_refusal_body(detail="outside\u009b2J".encode()), version=2),
            E.INVALID_VALUE)
    invalid("bad_scan_refusal_sequence.bin", "refusal sequence 2^63", "scan_refusal",
            header(6, raw_refusal_body(seq=2**63), version=2), E.INVALID_VALUE)
    invalid("bad_scan_refusal_utf8.bin", "refusal detail bytes ff fe", "scan_refusal",
            header(6, raw_refusal_body(detail=b"outside \xff\xfe"), version=2), E.BAD_UTF8)
    invalid("bad_scan_refusal_truncated.bin", "a refusal body that ends inside the sequence", "scan_refusal",
            header(6, raw_refusal_body()[:6], version=2), E.TRUNCATED)
    invalid("bad_scan_refusal_detail_length.bin", "a refusal detail length of 40 with 33 bytes left",
            "scan_refusal", header(6, raw_refusal_body()[:11] + bytes([40]) + raw_refusal_body()[12:], version=2),
            E.TRUNCATED)
    invalid("bad_scan_refusal_trailing.bin", "a byte after the refusal detail", "scan_refusal",
            header(6, raw_refusal_body(extra=b"\x00"), version=2), E.TRAILING_BYTES)
    invalid("bad_scan_refusal_reason_0_trailing.bin",
            "refusal reason 0 and a byte after the detail: the structural fault is reported first",
            "scan_refusal", header(6, raw_refusal_body(reason=0, extra=b"\x00"), version=2), E.TRAILING_BYTES)
    invalid("bad_scan_refusal_reason_0_utf8.bin",
            "refusal reason 0 and a detail that is not UTF-8: the structural fault is reported first",
            "scan_refusal", header(6, raw_refusal_body(reason=0, detail=b"\xc3"), version=2), E.BAD_UTF8)
    invalid("bad_trajectory_oversized.bin", "pose count 2097153 (only the count is present)",
            "trajectory_reply", header(4, raw_trajectory_body(n=wire.MAX_TRAJECTORY_POSES + 1, entries=())),
            E.OVERSIZED)
    invalid("bad_trajectory_truncated.bin", "a trajectory body that ends inside the pose count",
            "trajectory_reply", header(4, raw_trajectory_body()[:11]), E.TRUNCATED)
    invalid("bad_trajectory_pose_count.bin", "pose count 3 with two poses", "trajectory_reply",
            header(4, raw_trajectory_body(n=3)), E.INCONSISTENT_POSE_COUNT)
    invalid("bad_trajectory_trailing.bin", "five bytes after the last pose", "trajectory_reply",
            header(4, raw_trajectory_body(extra=b"\x00" * 5)), E.INCONSISTENT_POSE_COUNT)
    invalid("bad_trajectory_repeated_sequence.bin", "sequence 1 twice", "trajectory_reply",
            header(4, raw_trajectory_body(entries=((1, 0.0, 0.0, 0.0), (1, 1.0, 0.0, 0.0)))),
            E.INVALID_VALUE)
    invalid("bad_trajectory_decreasing_sequence.bin", "sequence 5 then 4", "trajectory_reply",
            header(4, raw_trajectory_body(entries=((5, 0.0, 0.0, 0.0), (4, 1.0, 0.0, 0.0)))),
            E.INVALID_VALUE)
    invalid("bad_trajectory_large_sequence.bin", "sequence 2^63", "trajectory_reply",
            header(4, raw_trajectory_body(entries=((2**63, 0.0, 0.0, 0.0),))), E.INVALID_VALUE)
    invalid("bad_trajectory_nan_pose.bin", "theta NaN", "trajectory_reply",
            header(4, raw_trajectory_body(entries=((0, 1.0, 2.0, float("nan")),))), E.INVALID_VALUE)
    invalid("bad_trajectory_inf_pose.bin", "x -inf", "trajectory_reply",
            header(4, raw_trajectory_body(entries=((0, float("-inf"), 2.0, 0.0),))), E.INVALID_VALUE)
    invalid("bad_trajectory_step.bin", "step 2^63", "trajectory_reply",
            header(4, raw_trajectory_body(step=2**63)), E.INVALID_VALUE)
    invalid("bad_trajectory_empty_session.bin", "an empty session id", "trajectory_reply",
            header(4, raw_trajectory_body(session=b"")), E.INVALID_VALUE)
    invalid("bad_trajectory_oversized_session.bin", "a 65-byte session id", "trajectory_reply",
            header(4, raw_trajectory_body(session=b"x" * 65)), E.OVERSIZED)
    invalid("bad_scan_file_truncated.bin", "a scan file whose last frame is cut short", "scan_file",
            wire.encode(basic) + good[:-1], E.TRUNCATED)
    invalid("bad_scan_file_pose.bin", "a scan file holding a pose reply", "scan_file",
            wire.encode(basic) + wire.encode(pose), E.UNKNOWN_TYPE)
    invalid("bad_scan_file_trajectory.bin", "a scan file holding a trajectory reply", "scan_file",
            wire.encode(basic) + wire.encode(wire.TrajectoryReply.of("s", 0, [])), E.UNKNOWN_TYPE)

    manifest = {"wire_version": wire.VERSION, "spec": "docs/wire-format.md", "vectors": entries}
    (HERE / "vectors.json").write_text(json.dumps(manifest, indent=1, ensure_ascii=False) + "\n")


if __name__ == "__main__":
    main()
