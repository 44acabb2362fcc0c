"""The golden wire vectors of testdata/wire (shared with slam-core's Java codec tests)."""

import json

import numpy as np
import pytest

from conftest import REPO
from stormslam_gateway import wire

VECTORS = REPO / "testdata" / "wire"
MANIFEST = json.loads((VECTORS / "vectors.json").read_text())


def scan_fields(f: wire.ScanFrame) -> dict:
    r = f.reading
    return {"session": f.session, "sequence": f.sequence, "stamp": r.stamp,
            "odometry": list(r.odometry), "mounting": list(r.mounting), "angle_min": r.angle_min,
            "angle_increment": r.angle_increment, "range_min": r.range_min,
            "range_max": r.range_max, "beam_count": r.beam_count,
            "ranges_bits": r.ranges.view(np.uint32).tolist()}


def fields(msg) -> dict:
    if isinstance(msg, wire.ScanFrame):
        return scan_fields(msg)
    if isinstance(msg, wire.PoseReply):
        return {"session": msg.session, "step": msg.step, "sequence": msg.sequence,
                "pose": list(msg.pose), "covariance": list(msg.covariance),
                "timings": [{"name": n, "ms": ms} for n, ms in msg.timings]}
    if isinstance(msg, wire.MapChanges):
        return {"session": msg.session, "step": msg.step, "base_step": msg.base_step,
                "width": msg.width, "height": msg.height, "resolution": msg.resolution,
                "origin_x": msg.origin_x, "origin_y": msg.origin_y, "base_column": msg.base_column,
                "base_row": msg.base_row,
                "patches": [{"column": p.column, "row": p.row, "width": p.width, "height": p.height,
                             "cells": p.cells.tolist()} for p in msg.patches]}
    if isinstance(msg, wire.MapAck):
        return {"session": msg.session, "step": msg.step, "whole_requested": msg.whole_requested}
    if isinstance(msg, wire.ScanRefusal):
        return {"session": msg.session, "sequence": msg.sequence, "reason": msg.reason.value,
                "detail": msg.detail}
    if isinstance(msg, wire.TrajectoryReply):
        return {"session": msg.session, "step": msg.step, "settled": msg.settled,
                "sequences": msg.sequences.tolist(), "poses": msg.poses.tolist()}
    return {"session": msg.session, "step": msg.step, "width": msg.width, "height": msg.height,
            "resolution": msg.resolution, "origin_x": msg.origin_x, "origin_y": msg.origin_y,
            "cells": msg.cells.tolist()}


def decode_vector(entry: dict, data: bytes):
    if entry["type"] == "scan_file":
        path = VECTORS / entry["file"]
        return wire.read_scan_file(path)
    return wire.decode(data)


@pytest.mark.parametrize("entry", [e for e in MANIFEST["vectors"] if e["valid"]], ids=lambda e: e["file"])
def test_valid_vector_decodes_and_reencodes_identically(entry):
    """Legacy vectors (version-1 map replies) decode; they re-encode in the version-2 layout."""
    data = (VECTORS / entry["file"]).read_bytes()
    decoded = decode_vector(entry, data)
    if entry["type"] == "scan_file":
        assert [scan_fields(f) for f in decoded] == entry["frames"]
        assert b"".join(wire.encode(f) for f in decoded) == data
    else:
        assert fields(decoded) == entry["message"]
        if entry.get("legacy"):
            assert wire.decode(wire.encode(decoded)).cells.tolist() == entry["message"]["cells"]
        else:
            assert wire.encode(decoded) == data


@pytest.mark.parametrize("entry", [e for e in MANIFEST["vectors"] if not e["valid"]], ids=lambda e: e["file"])
def test_invalid_vector_is_refused_with_its_kind(entry):
    data = (VECTORS / entry["file"]).read_bytes()
    with pytest.raises(wire.WireFormatError) as e:
        decode_vector(entry, data)
    assert e.value.kind.value == entry["error"], str(e.value)


def test_manifest_covers_every_file_and_error_kind():
    listed = {e["file"] for e in MANIFEST["vectors"]}
    assert listed == {p.name for p in VECTORS.glob("*.bin")}
    kinds = {e["error"] for e in MANIFEST["vectors"] if not e["valid"]}
    assert kinds == {k.value for k in wire.ErrorKind}
