"""Properties of the wire codec (Hypothesis; tools/fuzz.sh runs them with many examples):
decode(encode(x)) equals x for any valid message of every kind, and any bytes either decode or
are refused with a WireFormatError — never another exception."""

import dataclasses
import math
import struct

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from stormslam_gateway import wire
from stormslam_gateway.reading import LaserReading
from stormslam_gateway.wire import WireFormatError

# ---------------------------------------------------------------- valid messages


def names(limit: int):
    """Non-empty text whose UTF-8 form fits `limit` bytes."""
    return st.text(st.characters(exclude_categories=("Cs",)), min_size=1, max_size=limit).filter(
        lambda s: len(s.encode("utf-8")) <= limit)


sessions = names(wire.MAX_SESSION_BYTES)
counters = st.integers(0, wire.MAX_COUNTER)
finite = st.floats(allow_nan=False, allow_infinity=False)
poses = st.tuples(finite, finite, finite)


@st.composite
def scans(draw):
    n = draw(st.integers(1, 300))
    # any float32 bit patterns: NaN payloads, infinities, negative zero, subnormals
    ranges = np.frombuffer(draw(st.binary(min_size=4 * n, max_size=4 * n)), dtype="<f4").astype(np.float32)
    range_min = draw(st.floats(0, 1e6))
    range_max = range_min + draw(st.floats(1e-3, 1e300))  # range_min is at most 1e6: strictly larger
    increment = draw(finite.filter(lambda v: v != 0))
    reading = LaserReading(draw(finite), draw(poses), draw(poses), draw(finite), increment,
                           range_min, range_max, ranges)
    return wire.ScanFrame(draw(sessions), draw(counters), reading)


pose_replies = st.builds(
    wire.PoseReply, sessions, counters, counters, poses, st.tuples(*[finite] * 9),
    st.lists(st.tuples(names(wire.MAX_TIMING_NAME_BYTES), finite), max_size=wire.MAX_TIMINGS).map(tuple))

cells = st.integers(-1, 100)


@st.composite
def map_replies(draw):
    width, height = draw(st.integers(0, 40)), draw(st.integers(0, 40))
    grid = np.array(draw(st.lists(cells, min_size=width * height, max_size=width * height)), dtype=np.int8)
    return wire.MapReply(draw(sessions), draw(counters), width, height,
                         draw(st.floats(1e-9, 1e9)), draw(finite), draw(finite), grid)


@st.composite
def map_changes(draw):
    width, height = draw(st.integers(1, 40)), draw(st.integers(1, 40))
    patches = []
    for _ in range(draw(st.integers(0, 4))):
        column, row = draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1))
        w, h = draw(st.integers(1, width - column)), draw(st.integers(1, height - row))
        patch_cells = np.array(draw(st.lists(cells, min_size=w * h, max_size=w * h)), dtype=np.int8)
        patches.append(wire.MapPatch(column, row, w, h, patch_cells))
    step = draw(st.integers(1, wire.MAX_COUNTER))
    i32 = st.integers(-2**31, 2**31 - 1)
    return wire.MapChanges(draw(sessions), step, draw(st.integers(0, step - 1)), width, height,
                           draw(st.floats(1e-9, 1e9)), draw(finite), draw(finite), draw(i32), draw(i32),
                           tuple(patches))


map_acks = st.builds(wire.MapAck, sessions, counters, st.booleans())

# a refusal's detail: no control characters (U+0000-U+001F, U+007F), at most 255 bytes
details = st.text(st.characters(exclude_categories=("Cs",),
                                exclude_characters=[chr(c) for c in (*range(0x20), *range(0x7F, 0xA0))]),
                  min_size=1, max_size=wire.MAX_REFUSAL_DETAIL_BYTES).filter(
    lambda s: len(s.encode("utf-8")) <= wire.MAX_REFUSAL_DETAIL_BYTES)
scan_refusals = st.builds(wire.ScanRefusal, sessions, counters, st.sampled_from(wire.RefusalReason), details)


@st.composite
def trajectories(draw):
    sequences = sorted(draw(st.sets(counters, max_size=50)))
    entries = [(s, draw(poses)) for s in sequences]
    return wire.TrajectoryReply.of(draw(sessions), draw(counters), entries, settled=draw(st.booleans()))


messages = st.one_of(scans(), pose_replies, map_replies(), map_changes(), map_acks, scan_refusals,
                     trajectories())


def same(a, b) -> bool:
    """Field by field; floats and arrays bit for bit (NaN equals the same NaN)."""
    if dataclasses.is_dataclass(a):
        return type(a) is type(b) and all(
            same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, np.ndarray):
        return (isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape
                and a.tobytes() == b.tobytes())
    if isinstance(a, (tuple, list)):
        return isinstance(b, (tuple, list)) and len(a) == len(b) and all(map(same, a, b))
    if isinstance(a, float):
        return isinstance(b, float) and struct.pack("<d", a) == struct.pack("<d", b)
    return type(a) is type(b) and a == b


@given(messages)
def test_decode_inverts_encode(message):
    assert same(wire.decode(wire.encode(message)), message)


# ---------------------------------------------------------------- any bytes


def decodes_or_refuses(frame: bytes) -> None:
    """The documented outcomes: a message that re-encodes to a frame decoding to itself, or a
    WireFormatError of a known kind. Any other exception fails the property."""
    try:
        message = wire.decode(frame)
    except WireFormatError as e:
        assert isinstance(e.kind, wire.ErrorKind)
        return
    again = wire.encode(message)
    assert same(wire.decode(again), message)


@given(st.binary(max_size=4096))
def test_any_bytes_decode_or_are_refused(frame):
    decodes_or_refuses(frame)


@given(st.integers(wire.VERSION_1, wire.VERSION), st.integers(wire.TYPE_SCAN, wire.TYPE_SETTLED_TRAJECTORY_REPLY),
       st.binary(max_size=4096))
def test_any_body_behind_a_valid_header_decodes_or_is_refused(version, kind, body):
    decodes_or_refuses(wire.HEADER.pack(wire.MAGIC, version, kind, len(body)) + body)


@given(messages, st.data())
def test_a_damaged_frame_decodes_or_is_refused(message, data):
    frame = bytearray(wire.encode(message))
    for _ in range(data.draw(st.integers(1, 8), label="edits")):
        at = data.draw(st.integers(0, len(frame) - 1), label="at")
        edit = data.draw(st.sampled_from(["flip", "byte", "cut", "insert"]), label="edit")
        if edit == "flip":
            frame[at] ^= 1 << data.draw(st.integers(0, 7))
        elif edit == "byte":
            frame[at] = data.draw(st.integers(0, 255))
        elif edit == "cut":
            del frame[at:at + data.draw(st.integers(1, 16))]
        else:
            frame[at:at] = data.draw(st.binary(min_size=1, max_size=16))
        if not frame:
            break
    decodes_or_refuses(bytes(frame))


@given(st.lists(st.one_of(messages.map(wire.encode), st.binary(max_size=64)), max_size=4))
def test_any_concatenation_of_frames_is_read_or_refused_at_an_offset(parts):
    try:
        list(wire.iter_frames(b"".join(parts)))
    except WireFormatError as e:
        assert e.reason.startswith("frame at byte ")


@given(st.integers(0, 3), st.binary(max_size=255))
def test_a_refusal_with_any_detail_bytes_decodes_without_control_characters_or_is_refused(reason, detail):
    body = b"\x01s" + struct.pack("<QB", 7, reason) + bytes([len(detail)]) + detail
    try:
        message = wire.decode(wire.HEADER.pack(wire.MAGIC, wire.VERSION, wire.TYPE_SCAN_REFUSAL, len(body)) + body)
    except WireFormatError as e:
        assert isinstance(e.kind, wire.ErrorKind)
        return
    assert message.detail.encode("utf-8") == detail and reason in (1, 2)
    assert not any(ord(c) < 0x20 or 0x7F <= ord(c) <= 0x9F for c in message.detail)
