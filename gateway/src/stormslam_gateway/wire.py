"""The stormslam wire format, versions 1 and 2 (docs/wire-format.md): encode and decode frames.

Every frame is a 12-byte header (magic "SSLM", u16 version, u16 type, u32 body length) and a
body, all little-endian. Version 2 changed the map reply (whole, or the changes since a map the
gateway acknowledged) and added the map acknowledgement and the scan refusal; a frame is written
with the oldest version whose layout it follows, so scans and pose and trajectory replies stay
version 1. Constructing a message validates it, so nothing invalid is encoded and
every decoded message is valid. Any problem raises WireFormatError with a kind and a reason.
"""

import enum
import math
import re
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .geometry import Pose
from .reading import LaserReading

MAGIC = b"SSLM"
VERSION = 2  # the newest this module reads and writes
VERSION_1 = 1
TYPE_SCAN = 1
TYPE_POSE_REPLY = 2
TYPE_MAP_REPLY = 3
TYPE_TRAJECTORY_REPLY = 4
TYPE_MAP_ACK = 5  # version 2, gateway -> cloud
TYPE_SCAN_REFUSAL = 6  # version 2, cloud -> gateway
TYPE_SETTLED_TRAJECTORY_REPLY = 7  # version 2, cloud -> gateway: type 4's layout, settled
MAP_WHOLE, MAP_CHANGES = 0, 1  # version-2 map reply forms
MAX_PATCH_SIDE = 0xFFFF
HEADER = struct.Struct("<4sHHI")
HEADER_SIZE = HEADER.size  # 12

MAX_BEAMS = 8192  # = slam-core LaserParams.MAX_BEAMS
MAX_CELLS = 64 * 1024 * 1024
MAX_TRAJECTORY_POSES = 2 * 1024 * 1024
MAX_SESSION_BYTES = 64
MAX_TIMINGS = 64
MAX_TIMING_NAME_BYTES = 64
MAX_REFUSAL_DETAIL_BYTES = 255
MAX_FRAME_BYTES = 80 * 1024 * 1024
MAX_COUNTER = 2**63 - 1  # step and sequence: u64 on the wire, below 2^63 (a Java long)

_SCAN_FIXED = struct.Struct("<Qd3d3d4dI")  # sequence, stamp, odometry, mounting, limits, n
_POSE_FIXED = struct.Struct("<QQ3d9dH")  # step, sequence, pose, covariance, timing count
_MAP_FIXED_V1 = struct.Struct("<QIIddd")  # step, width, height, resolution, origin x, y
_MAP_FIXED = struct.Struct("<QIIdddB")  # the same and the form
_CHANGES_FIXED = struct.Struct("<QiiI")  # base step, base column, base row, patch count
_PATCH_HEADER = struct.Struct("<IIHH")  # column, row, width, height
_ACK = struct.Struct("<QB")  # step, whole map requested
_REFUSAL = struct.Struct("<QB")  # sequence, reason
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f]")  # refused in a refusal's detail: a gateway prints it
_TRAJECTORY_FIXED = struct.Struct("<QI")  # step, pose count
_TRAJECTORY_ENTRY = np.dtype([("sequence", "<u8"), ("x", "<f8"), ("y", "<f8"), ("theta", "<f8")])  # 32 bytes


class ErrorKind(enum.Enum):
    TRUNCATED = "truncated"
    OVERSIZED = "oversized"
    BAD_MAGIC = "bad_magic"
    UNKNOWN_VERSION = "unknown_version"
    UNKNOWN_TYPE = "unknown_type"
    INCONSISTENT_BEAM_COUNT = "inconsistent_beam_count"
    INCONSISTENT_CELL_COUNT = "inconsistent_cell_count"
    INCONSISTENT_POSE_COUNT = "inconsistent_pose_count"
    BAD_UTF8 = "bad_utf8"
    TRAILING_BYTES = "trailing_bytes"
    INVALID_VALUE = "invalid_value"


class RefusalReason(enum.Enum):
    """Why the cloud refused a scan (scan refusal, type 6); the value is the name the docs, the
    golden vectors and run.json use, REFUSAL_CODES the number on the wire."""
    BEAM_COUNT = "beam_count"  # the scan's beam count is not the session's (its first scan's)
    MAP_EXTENT = "map_extent"  # its odometry lies outside the map's extent (maxMapExtent)
    SCAN_RATE = "scan_rate"  # the session sends faster than the topology's --max-scan-rate


REFUSAL_CODES = {RefusalReason.BEAM_COUNT: 1, RefusalReason.MAP_EXTENT: 2, RefusalReason.SCAN_RATE: 3}
_REFUSAL_REASONS = {code: reason for reason, code in REFUSAL_CODES.items()}


class WireFormatError(Exception):
    """A frame that is not valid stormslam wire format; `kind` says why, the message explains."""

    def __init__(self, kind: ErrorKind, reason: str):
        super().__init__(f"{kind.value}: {reason}")
        self.kind = kind
        self.reason = reason


def _invalid(cond: bool, reason: str) -> None:
    if not cond:
        raise WireFormatError(ErrorKind.INVALID_VALUE, reason)


def _check_finite(name: str, *values: float) -> None:
    _invalid(all(math.isfinite(v) for v in values), f"{name} is not finite: {values}")


def _check_counter(name: str, value: int) -> None:
    _invalid(0 <= value <= MAX_COUNTER, f"{name} {value} outside [0, 2^63-1]")


def _check_name(what: str, text: str, limit: int) -> bytes:
    raw = text.encode("utf-8")
    if len(raw) > limit:
        raise WireFormatError(ErrorKind.OVERSIZED, f"{what} has {len(raw)} bytes, limit {limit}")
    _invalid(len(raw) > 0, f"{what} is empty")
    return raw


@dataclass(frozen=True, eq=False)
class ScanFrame:
    session: str
    sequence: int
    reading: LaserReading

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("sequence", self.sequence)
        r = self.reading
        n = len(r.ranges)
        if n > MAX_BEAMS:
            raise WireFormatError(ErrorKind.OVERSIZED, f"{n} beams, limit {MAX_BEAMS}")
        _invalid(n >= 1, "scan has no beams")
        _invalid(r.ranges.dtype == np.float32, "ranges must be float32")
        _check_finite("stamp", r.stamp)
        _check_finite("odometry", *r.odometry)
        _check_finite("mounting", *r.mounting)
        _check_finite("beam angles", r.angle_min, r.angle_increment)
        _invalid(r.angle_increment != 0, "angle_increment is 0")
        _invalid(r.range_min >= 0 and r.range_max > r.range_min and math.isfinite(r.range_max),
                 f"bad range limits: range_min={r.range_min} range_max={r.range_max}")


@dataclass(frozen=True, eq=False)
class PoseReply:
    session: str
    step: int
    sequence: int  # of the reading this pose answers
    pose: Pose
    covariance: tuple[float, ...]  # 3×3 row-major over (x, y, theta)
    timings: tuple[tuple[str, float], ...]  # (name, milliseconds), in order

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("step", self.step)
        _check_counter("sequence", self.sequence)
        _check_finite("pose", *self.pose)
        _invalid(len(self.covariance) == 9, "covariance needs 9 values")
        _check_finite("covariance", *self.covariance)
        if len(self.timings) > MAX_TIMINGS:
            raise WireFormatError(ErrorKind.OVERSIZED,
                                  f"{len(self.timings)} timings, limit {MAX_TIMINGS}")
        for name, ms in self.timings:
            _check_name("timing name", name, MAX_TIMING_NAME_BYTES)
            _check_finite(f"timing {name}", ms)


@dataclass(frozen=True, eq=False)
class MapReply:
    session: str
    step: int
    width: int
    height: int
    resolution: float
    origin_x: float  # world position of the lower-left corner of cell (0, 0)
    origin_y: float
    cells: np.ndarray  # int8, cell (i, j) at [j·width + i], row 0 at the bottom

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("step", self.step)
        _check_map_size(self.width, self.height)
        _invalid(self.cells.dtype == np.int8 and self.cells.shape == (self.width * self.height,),
                 "cells must be width·height int8 values")
        _invalid(math.isfinite(self.resolution) and self.resolution > 0,
                 f"resolution must be positive: {self.resolution}")
        _check_finite("origin", self.origin_x, self.origin_y)
        _invalid(bool(np.all(self.cells >= -1) and np.all(self.cells <= 100)),
                 "cells must be -1 (unknown) or 0..100")


@dataclass(frozen=True, eq=False)
class MapPatch:
    """width × height cells whose lower-left one is (column, row) of the map, rows from the bottom."""
    column: int
    row: int
    width: int
    height: int
    cells: np.ndarray  # int8, width·height values

    def __post_init__(self):
        _invalid(1 <= self.width <= MAX_PATCH_SIDE and 1 <= self.height <= MAX_PATCH_SIDE,
                 f"patch of {self.width}x{self.height} cells")
        _invalid(self.column >= 0 and self.row >= 0, f"patch at ({self.column}, {self.row})")
        _invalid(self.cells.dtype == np.int8 and self.cells.shape == (self.width * self.height,),
                 "patch cells must be width·height int8 values")
        _invalid(bool(np.all(self.cells >= -1) and np.all(self.cells <= 100)),
                 "cells must be -1 (unknown) or 0..100")


@dataclass(frozen=True, eq=False)
class MapChanges:
    """A version-2 map reply holding only what changed since the map of `base_step`: the new
    map's size and origin, where the base map's cell (0, 0) lands in it, and the patches that
    differ (maps.apply_changes assembles the map)."""
    session: str
    step: int
    base_step: int
    width: int
    height: int
    resolution: float
    origin_x: float
    origin_y: float
    base_column: int
    base_row: int
    patches: tuple[MapPatch, ...]

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("step", self.step)
        _check_counter("base step", self.base_step)
        _invalid(self.base_step < self.step, f"base step {self.base_step} is not before step {self.step}")
        _check_map_size(self.width, self.height)
        _invalid(math.isfinite(self.resolution) and self.resolution > 0,
                 f"resolution must be positive: {self.resolution}")
        _check_finite("origin", self.origin_x, self.origin_y)
        _invalid(-2**31 <= self.base_column < 2**31 and -2**31 <= self.base_row < 2**31,
                 "base offset outside i32")
        for p in self.patches:
            _patch_inside(p.column, p.row, p.width, p.height, self.width, self.height)


@dataclass(frozen=True)
class MapAck:
    """Gateway -> cloud (version 2): the gateway holds the map of `step`; or, with
    `whole_requested`, it could not assemble the reply of `step` and asks for a whole map."""
    session: str
    step: int
    whole_requested: bool = False

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("step", self.step)


@dataclass(frozen=True)
class ScanRefusal:
    """Cloud -> gateway (version 2), in place of a pose reply: the cloud will never take the scan
    of `sequence` (it breaks a per-session limit); `detail` explains why, for a person."""
    session: str
    sequence: int
    reason: RefusalReason
    detail: str

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("sequence", self.sequence)
        _invalid(isinstance(self.reason, RefusalReason),
                 f"refusal reason {self.reason!r}, expected 1 (beam_count), 2 (map_extent) or 3 (scan_rate)")
        _check_name("refusal detail", self.detail, MAX_REFUSAL_DETAIL_BYTES)
        if control := _CONTROL.search(self.detail):
            raise WireFormatError(ErrorKind.INVALID_VALUE,
                                  f"refusal detail holds the control character U+{ord(control.group()):04X}")


def _patch_inside(column, row, w, h, width, height) -> None:
    _invalid(column + w <= width and row + h <= height,
             f"patch at ({column}, {row}) of {w}x{h} leaves the {width}x{height} map")


def _check_map_size(width: int, height: int) -> None:
    if width > MAX_CELLS or height > MAX_CELLS or width * height > MAX_CELLS:
        raise WireFormatError(ErrorKind.OVERSIZED, f"map {width}x{height} exceeds {MAX_CELLS} cells")


@dataclass(frozen=True, eq=False)
class TrajectoryReply:
    """The best particle's smoothed trajectory after filter step `step`: its corrected pose for
    the scan of each sequence (what the serial core writes as trajectory.tum). A settled one
    (type 7) was built when the session went quiet, with every refinement of the serial core's
    end of run; the others (type 4) are dead-reckoned between processed readings."""
    session: str
    step: int
    sequences: np.ndarray  # uint64, shape (n,), strictly increasing, each below 2^63
    poses: np.ndarray  # float64, shape (n, 3): x, y, theta in the map frame
    settled: bool = False

    def __post_init__(self):
        _check_name("session", self.session, MAX_SESSION_BYTES)
        _check_counter("step", self.step)
        n = len(self.sequences)
        if n > MAX_TRAJECTORY_POSES:
            raise WireFormatError(ErrorKind.OVERSIZED, f"{n} trajectory poses, limit {MAX_TRAJECTORY_POSES}")
        _invalid(self.sequences.dtype == np.uint64 and self.sequences.shape == (n,),
                 "sequences must be n uint64 values")
        _invalid(self.poses.dtype == np.float64 and self.poses.shape == (n, 3),
                 "poses must be n×3 float64 values")
        _invalid(bool(np.all(self.sequences <= MAX_COUNTER)), "a sequence is at least 2^63")
        _invalid(bool(np.all(self.sequences[1:] > self.sequences[:-1])), "sequences must increase strictly")
        _invalid(bool(np.all(np.isfinite(self.poses))), "a trajectory pose is not finite")

    @classmethod
    def of(cls, session: str, step: int, entries, settled: bool = False) -> "TrajectoryReply":
        """From (sequence, pose) pairs."""
        entries = list(entries)
        sequences = np.array([s for s, _ in entries], dtype=np.uint64)
        poses = np.array([p for _, p in entries], dtype=np.float64).reshape(len(entries), 3)
        return cls(session, step, sequences, poses, settled)

    def items(self) -> Iterator[tuple[int, Pose]]:
        """(sequence, pose) pairs, as Python ints and floats."""
        return zip(self.sequences.tolist(), map(tuple, self.poses.tolist()))


Message = ScanFrame | PoseReply | MapReply | TrajectoryReply | MapChanges | MapAck | ScanRefusal


# ---------------------------------------------------------------- encoding

def _name_bytes(text: str) -> bytes:
    raw = text.encode("utf-8")
    return bytes([len(raw)]) + raw


def encode(msg: Message) -> bytes:
    """The frame for one (already validated) message."""
    if isinstance(msg, ScanFrame):
        r = msg.reading
        body = b"".join([
            _name_bytes(msg.session),
            _SCAN_FIXED.pack(msg.sequence, r.stamp, *r.odometry, *r.mounting, r.angle_min,
                             r.angle_increment, r.range_min, r.range_max, len(r.ranges)),
            r.ranges.astype("<f4", copy=False).tobytes(),
        ])
        kind, version = TYPE_SCAN, VERSION_1
    elif isinstance(msg, PoseReply):
        parts = [_name_bytes(msg.session),
                 _POSE_FIXED.pack(msg.step, msg.sequence, *msg.pose, *msg.covariance,
                                  len(msg.timings))]
        for name, ms in msg.timings:
            parts += [_name_bytes(name), struct.pack("<d", ms)]
        body = b"".join(parts)
        kind, version = TYPE_POSE_REPLY, VERSION_1
    elif isinstance(msg, MapReply):
        body = b"".join([
            _name_bytes(msg.session),
            _MAP_FIXED.pack(msg.step, msg.width, msg.height, msg.resolution, msg.origin_x,
                            msg.origin_y, MAP_WHOLE),
            msg.cells.tobytes(),
        ])
        kind, version = TYPE_MAP_REPLY, VERSION
    elif isinstance(msg, MapChanges):
        parts = [_name_bytes(msg.session),
                 _MAP_FIXED.pack(msg.step, msg.width, msg.height, msg.resolution, msg.origin_x,
                                 msg.origin_y, MAP_CHANGES),
                 _CHANGES_FIXED.pack(msg.base_step, msg.base_column, msg.base_row, len(msg.patches))]
        for p in msg.patches:
            parts += [_PATCH_HEADER.pack(p.column, p.row, p.width, p.height), p.cells.tobytes()]
        body = b"".join(parts)
        kind, version = TYPE_MAP_REPLY, VERSION
    elif isinstance(msg, MapAck):
        body = _name_bytes(msg.session) + _ACK.pack(msg.step, int(msg.whole_requested))
        kind, version = TYPE_MAP_ACK, VERSION
    elif isinstance(msg, ScanRefusal):
        body = (_name_bytes(msg.session) + _REFUSAL.pack(msg.sequence, REFUSAL_CODES[msg.reason])
                + _name_bytes(msg.detail))
        kind, version = TYPE_SCAN_REFUSAL, VERSION
    elif isinstance(msg, TrajectoryReply):
        entries = np.empty(len(msg.sequences), dtype=_TRAJECTORY_ENTRY)
        entries["sequence"] = msg.sequences
        entries["x"], entries["y"], entries["theta"] = msg.poses.T
        body = b"".join([_name_bytes(msg.session),
                         _TRAJECTORY_FIXED.pack(msg.step, len(msg.sequences)), entries.tobytes()])
        kind, version = ((TYPE_SETTLED_TRAJECTORY_REPLY, VERSION) if msg.settled
                         else (TYPE_TRAJECTORY_REPLY, VERSION_1))
    else:
        raise TypeError(f"not a wire message: {type(msg).__name__}")
    return HEADER.pack(MAGIC, version, kind, len(body)) + body


# ---------------------------------------------------------------- decoding

class _Cursor:
    """Reads fields from a body, refusing to run past its end."""

    def __init__(self, body: memoryview):
        self.body = body
        self.pos = 0

    @property
    def remaining(self) -> int:
        return len(self.body) - self.pos

    def take(self, n: int, field: str) -> memoryview:
        if n > self.remaining:
            raise WireFormatError(ErrorKind.TRUNCATED,
                                  f"body of {len(self.body)} bytes ends inside {field}")
        chunk = self.body[self.pos:self.pos + n]
        self.pos += n
        return chunk

    def unpack(self, st: struct.Struct, field: str) -> tuple:
        return st.unpack(self.take(st.size, field))

    def name(self, what: str, limit: int) -> str:
        (n,) = self.take(1, f"{what} length")
        if n > limit:
            raise WireFormatError(ErrorKind.OVERSIZED, f"{what} has {n} bytes, limit {limit}")
        raw = bytes(self.take(n, what))
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError as e:
            raise WireFormatError(ErrorKind.BAD_UTF8, f"{what} is not UTF-8: {e.reason}") from None


def read_header(buf: bytes | memoryview) -> tuple[int, int]:
    """Checks a frame header at the start of buf; returns (type, body length)."""
    _, kind, length = _read_header(buf)
    return kind, length


def _read_header(buf: bytes | memoryview) -> tuple[int, int, int]:
    """(version, type, body length) of the frame header at the start of buf."""
    if len(buf) < HEADER_SIZE:
        raise WireFormatError(ErrorKind.TRUNCATED, f"{len(buf)} bytes, a header needs {HEADER_SIZE}")
    magic, version, kind, length = HEADER.unpack_from(buf, 0)
    if magic != MAGIC:
        raise WireFormatError(ErrorKind.BAD_MAGIC, f"magic {bytes(magic)!r}, expected {MAGIC!r}")
    if not VERSION_1 <= version <= VERSION:
        raise WireFormatError(ErrorKind.UNKNOWN_VERSION,
                              f"version {version}, this reader knows {VERSION_1} to {VERSION}")
    if not TYPE_SCAN <= kind <= (TYPE_TRAJECTORY_REPLY if version == VERSION_1 else TYPE_SETTLED_TRAJECTORY_REPLY):
        raise WireFormatError(ErrorKind.UNKNOWN_TYPE, f"message type {kind} in version {version}")
    if HEADER_SIZE + length > MAX_FRAME_BYTES:
        raise WireFormatError(ErrorKind.OVERSIZED,
                              f"frame of {HEADER_SIZE + length} bytes, limit {MAX_FRAME_BYTES}")
    return version, kind, length


def decode(buf: bytes | memoryview) -> Message:
    """Decodes exactly one frame (no bytes after it)."""
    buf = memoryview(buf).cast("B")
    version, kind, length = _read_header(buf)
    end = HEADER_SIZE + length
    if len(buf) < end:
        raise WireFormatError(ErrorKind.TRUNCATED, f"{len(buf)} bytes, the frame declares {end}")
    if len(buf) > end:
        raise WireFormatError(ErrorKind.TRAILING_BYTES, f"{len(buf) - end} bytes after the frame")
    cur = _Cursor(buf[HEADER_SIZE:end])
    session = cur.name("session", MAX_SESSION_BYTES)
    if kind == TYPE_SCAN:
        return _decode_scan(cur, session)
    if kind == TYPE_POSE_REPLY:
        return _decode_pose(cur, session)
    if kind == TYPE_MAP_REPLY:
        return _decode_map_v1(cur, session) if version == VERSION_1 else _decode_map(cur, session)
    if kind == TYPE_MAP_ACK:
        return _decode_ack(cur, session)
    if kind == TYPE_SCAN_REFUSAL:
        return _decode_refusal(cur, session)
    return _decode_trajectory(cur, session, settled=kind == TYPE_SETTLED_TRAJECTORY_REPLY)


def _decode_scan(cur: _Cursor, session: str) -> ScanFrame:
    f = cur.unpack(_SCAN_FIXED, "scan fields")
    n = f[12]
    if n > MAX_BEAMS:
        raise WireFormatError(ErrorKind.OVERSIZED, f"{n} beams, limit {MAX_BEAMS}")
    if cur.remaining != 4 * n:
        raise WireFormatError(ErrorKind.INCONSISTENT_BEAM_COUNT,
                              f"beam count {n} needs {4 * n} bytes of ranges, body has {cur.remaining}")
    ranges = np.frombuffer(cur.take(4 * n, "ranges"), dtype="<f4").astype(np.float32)
    reading = LaserReading(stamp=f[1], odometry=tuple(f[2:5]), mounting=tuple(f[5:8]),
                           angle_min=f[8], angle_increment=f[9], range_min=f[10],
                           range_max=f[11], ranges=ranges)
    return ScanFrame(session, f[0], reading)


def _decode_pose(cur: _Cursor, session: str) -> PoseReply:
    f = cur.unpack(_POSE_FIXED, "pose fields")
    count = f[14]
    if count > MAX_TIMINGS:
        raise WireFormatError(ErrorKind.OVERSIZED, f"{count} timings, limit {MAX_TIMINGS}")
    timings = []
    for _ in range(count):
        name = cur.name("timing name", MAX_TIMING_NAME_BYTES)
        (ms,) = struct.unpack("<d", cur.take(8, f"timing {name}"))
        timings.append((name, ms))
    if cur.remaining:
        raise WireFormatError(ErrorKind.TRAILING_BYTES, f"{cur.remaining} bytes after the timings")
    return PoseReply(session, f[0], f[1], tuple(f[2:5]), tuple(f[5:14]), tuple(timings))


def _decode_map_v1(cur: _Cursor, session: str) -> MapReply:
    step, width, height, resolution, ox, oy = cur.unpack(_MAP_FIXED_V1, "map fields")
    _check_map_size(width, height)
    return _whole_map(cur, session, step, width, height, resolution, ox, oy)


def _decode_map(cur: _Cursor, session: str) -> MapReply | MapChanges:
    step, width, height, resolution, ox, oy, form = cur.unpack(_MAP_FIXED, "map fields")
    _check_map_size(width, height)
    _invalid(form in (MAP_WHOLE, MAP_CHANGES), f"map form {form}")
    if form == MAP_WHOLE:
        return _whole_map(cur, session, step, width, height, resolution, ox, oy)
    base_step, base_column, base_row, count = cur.unpack(_CHANGES_FIXED, "map changes fields")
    patches = []
    for k in range(count):
        column, row, w, h = cur.unpack(_PATCH_HEADER, f"patch {k}")
        _patch_inside(column, row, w, h, width, height)
        cells = np.frombuffer(cur.take(w * h, f"cells of patch {k}"), dtype=np.int8).copy()
        patches.append(MapPatch(column, row, w, h, cells))
    if cur.remaining:
        raise WireFormatError(ErrorKind.TRAILING_BYTES, f"{cur.remaining} bytes after the patches")
    return MapChanges(session, step, base_step, width, height, resolution, ox, oy, base_column,
                      base_row, tuple(patches))


def _decode_ack(cur: _Cursor, session: str) -> MapAck:
    step, whole = cur.unpack(_ACK, "map ack fields")
    if cur.remaining:
        raise WireFormatError(ErrorKind.TRAILING_BYTES, f"{cur.remaining} bytes after the map ack")
    _invalid(whole in (0, 1), f"map ack flag {whole}")
    return MapAck(session, step, bool(whole))


def _decode_refusal(cur: _Cursor, session: str) -> ScanRefusal:
    sequence, code = cur.unpack(_REFUSAL, "scan refusal fields")
    detail = cur.name("refusal detail", MAX_REFUSAL_DETAIL_BYTES)
    if cur.remaining:
        raise WireFormatError(ErrorKind.TRAILING_BYTES, f"{cur.remaining} bytes after the refusal detail")
    # the value rules (session, sequence, reason, detail, in that order) are the constructor's: an
    # unknown reason code goes to it as the number, which it refuses
    return ScanRefusal(session, sequence, _REFUSAL_REASONS.get(code, code), detail)


def _whole_map(cur: _Cursor, session: str, step, width, height, resolution, ox, oy) -> MapReply:
    if cur.remaining != width * height:
        raise WireFormatError(ErrorKind.INCONSISTENT_CELL_COUNT,
                              f"map {width}x{height} needs {width * height} cell bytes, body has {cur.remaining}")
    cells = np.frombuffer(cur.take(width * height, "cells"), dtype=np.int8).copy()
    return MapReply(session, step, width, height, resolution, ox, oy, cells)


def _decode_trajectory(cur: _Cursor, session: str, settled: bool) -> TrajectoryReply:
    step, n = cur.unpack(_TRAJECTORY_FIXED, "trajectory fields")
    if n > MAX_TRAJECTORY_POSES:
        raise WireFormatError(ErrorKind.OVERSIZED, f"{n} trajectory poses, limit {MAX_TRAJECTORY_POSES}")
    size = _TRAJECTORY_ENTRY.itemsize * n
    if cur.remaining != size:
        raise WireFormatError(ErrorKind.INCONSISTENT_POSE_COUNT,
                              f"pose count {n} needs {size} bytes of poses, body has {cur.remaining}")
    entries = np.frombuffer(cur.take(size, "poses"), dtype=_TRAJECTORY_ENTRY)
    poses = np.stack([entries["x"], entries["y"], entries["theta"]], axis=1).astype(np.float64)
    return TrajectoryReply(session, step, entries["sequence"].astype(np.uint64), poses.reshape(n, 3),
                           settled)


# ---------------------------------------------------------------- scan files

def iter_frames(data: bytes) -> Iterator[Message]:
    """Decodes a concatenation of frames; an error names the byte offset of the bad frame."""
    view = memoryview(data)
    pos = 0
    while pos < len(view):
        try:
            _, length = read_header(view[pos:])
            yield decode(view[pos:pos + HEADER_SIZE + length])
        except WireFormatError as e:
            raise WireFormatError(e.kind, f"frame at byte {pos}: {e.reason}") from None
        pos += HEADER_SIZE + length


def read_scan_file(path: Path) -> list[ScanFrame]:
    """A wire-format scan file: scan frames back to back, nothing else."""
    frames = []
    for msg in iter_frames(Path(path).read_bytes()):
        if not isinstance(msg, ScanFrame):
            raise WireFormatError(ErrorKind.UNKNOWN_TYPE,
                                  f"{path}: a scan file holds only scan frames, found {type(msg).__name__}")
        frames.append(msg)
    return frames


def write_scan_file(path: Path, frames: list[ScanFrame]) -> None:
    with open(path, "wb") as out:
        for frame in frames:
            out.write(encode(frame))
