"""What replay writes: the TUM trajectory, the map (map_server PGM + YAML, and PNG), timings.csv."""

import csv
import math
import struct
import tempfile
import zlib
from pathlib import Path

import numpy as np

from .errors import GatewayError
from .geometry import Pose, yaw_to_quaternion
from .wire import MapReply

# map_server "trinary" conventions
OCCUPIED_THRESH = 0.65
FREE_THRESH = 0.196
PIXEL_OCCUPIED, PIXEL_FREE, PIXEL_UNKNOWN = 0, 254, 205


def prepare_directory(directory: Path) -> None:
    """Creates the output folder if needed and makes sure a file can be written there, before any
    work starts (the Java commands' OutputDir does the same)."""
    if directory.exists() and not directory.is_dir():
        raise GatewayError(f"{directory}: exists and is not a directory (--out needs a folder)")
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=directory, prefix=".write-test"):
            pass
    except OSError as e:
        raise GatewayError(f"{directory}: cannot write there ({(e.strerror or str(e)).lower()})") from None


def check_output_file(path: Path) -> None:
    """An output file must be a new or regular file in a folder that exists and can be written."""
    if path.is_dir():
        raise GatewayError(f"{path}: is a directory (the output is a file)")
    if not path.parent.is_dir():
        raise GatewayError(f"{path}: no folder {path.parent} to write it in")
    try:
        with tempfile.TemporaryFile(dir=path.parent, prefix=".write-test"):
            pass
    except OSError as e:
        raise GatewayError(f"{path}: cannot write there ({(e.strerror or str(e)).lower()})") from None


def write_tum(path: Path, stamps: list[float], poses: list[Pose]) -> None:
    """`stamp x y 0 0 0 qz qw` per line (TUM / evo), formatted as slam-core's TrajectoryWriter:
    stamps with 6 decimals, the rest with 10."""
    with open(path, "w") as out:
        for t, (x, y, theta) in zip(stamps, poses, strict=True):
            _, _, qz, qw = yaw_to_quaternion(theta)
            out.write(f"{t:.6f} {x + 0.0:.10f} {y + 0.0:.10f} 0 0 0 {qz + 0.0:.10f} {qw:.10f}\n")


def map_image(m: MapReply) -> np.ndarray:
    """The trinary image, first row = highest y (the map's last row)."""
    cells = m.cells.reshape(m.height, m.width).astype(np.int16)
    img = np.full(cells.shape, PIXEL_UNKNOWN, dtype=np.uint8)
    known = cells >= 0
    img[known & (cells / 100.0 > OCCUPIED_THRESH)] = PIXEL_OCCUPIED
    img[known & (cells / 100.0 < FREE_THRESH)] = PIXEL_FREE
    return img[::-1]


def write_map(directory: Path, m: MapReply, name: str = "map") -> bool:
    """Writes name.pgm, name.yaml and name.png; False (nothing written) for an empty map."""
    if m.width == 0 or m.height == 0:
        return False
    img = map_image(m)
    (directory / f"{name}.pgm").write_bytes(f"P5\n{m.width} {m.height}\n255\n".encode() + img.tobytes())
    (directory / f"{name}.png").write_bytes(encode_png(img))
    (directory / f"{name}.yaml").write_text(
        f"image: {name}.pgm\nmode: trinary\nresolution: {_plain(m.resolution)}\n"
        f"origin: [{_plain(m.origin_x)}, {_plain(m.origin_y)}, 0.0]\nnegate: 0\n"
        f"occupied_thresh: {OCCUPIED_THRESH}\nfree_thresh: {FREE_THRESH}\n")
    return True


def _plain(v: float) -> str:
    """Shortest round-trip decimal without an exponent (YAML 1.1 reads 1e-05 as a string)."""
    return np.format_float_positional(v, unique=True, trim="0")


def encode_png(img: np.ndarray, level: int = 6) -> bytes:
    """An 8-bit greyscale PNG (zlib `level`)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    height, width = img.shape
    raw = b"".join(b"\x00" + img[row].tobytes() for row in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, level)) + chunk(b"IEND", b""))


def write_timings(path: Path, rows: list[dict]) -> None:
    """One row per answered reading: reading (its index = wire sequence), stamp, latency_ms,
    map_bytes (bytes of the map replies that arrived with it, empty if none), then one column per
    name of the replies' timing traces, in order of first appearance."""
    names: list[str] = []
    for row in rows:
        names += [n for n in row["trace"] if n not in names]
    with open(path, "w", newline="") as out:
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["reading", "stamp", "latency_ms", "map_bytes", *names])
        for row in rows:
            trace = row["trace"]
            map_bytes = row.get("map_bytes")
            w.writerow([row["sequence"], f"{row['stamp']:.6f}", f"{row['latency_ms']:.3f}",
                        "" if map_bytes is None else map_bytes,
                        *(f"{trace[n]:.3f}" if n in trace and math.isfinite(trace[n]) else "" for n in names)])
