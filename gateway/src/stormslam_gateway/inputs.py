"""Opens any supported input as a list of LaserReadings, recognised by content with the rules of
docs/input-formats.md, which slam-core's LogReaders.detect follows too (both pass
testdata/readers/formats.json): a directory holding metadata.yaml (a ROS2 bag) or a file starting
with the ROS1 (#ROSBAG V2.0), MCAP or SQLite magic is a bag; SSLM a wire-format scan file;
otherwise the first non-blank line decides: `#` or a CARMEN message name means CARMEN, a number
before the first comma Simbad CSV."""

import logging
from dataclasses import dataclass, field
from pathlib import Path

from .bag import BagOptions, read_bag
from .carmen import read_carmen
from .errors import GatewayError
from .pairing import pair
from .reading import LaserReading
from .simbad import read_simbad
from .textlog import NUMBER
from .wire import MAGIC, WireFormatError, read_scan_file

log = logging.getLogger(__name__)

CARMEN_MESSAGES = {"FLASER", "ROBOTLASER1", "ODOM", "PARAM", "SYNC", "TRUEPOS", "RLASER"}
BAG_MAGICS = (b"#ROSBAG V2.0", b"\x89MCAP0\r\n", b"SQLite format 3\x00")
NOT_AN_INPUT = "not a bag, CARMEN log, Simbad CSV or wire file"
HEAD_BYTES = 1 << 20  # detection reads no further; any valid first line is far shorter


@dataclass
class InputOptions:
    bag: BagOptions = field(default_factory=BagOptions)
    pairing: str = "latest"


def input_kind(path: Path) -> str:
    """"bag", "wire", "carmen" or "simbad"; a GatewayError naming the file and the reason otherwise."""
    if path.is_dir():
        if (path / "metadata.yaml").is_file():
            return "bag"
        raise GatewayError(f"{path}: is a directory (and not a ROS2 bag: no metadata.yaml)")
    if not path.exists():
        raise GatewayError(f"{path}: no such file")
    try:
        with open(path, "rb") as f:
            head = f.read(HEAD_BYTES)
    except PermissionError:
        raise GatewayError(f"{path}: cannot be read (permission denied)") from None
    if head.startswith(BAG_MAGICS):
        return "bag"
    if head.startswith(MAGIC):
        return "wire"
    # lines end at LF, CR LF or CR, as Java's readLine has them
    for number, raw in enumerate(head.splitlines(), start=1):
        try:
            line = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise GatewayError(f"{path}:{number}: {NOT_AN_INPUT} (not UTF-8 text)") from None
        words = line.split()
        if not words:
            continue
        if words[0].startswith("#") or words[0] in CARMEN_MESSAGES or words[0].startswith("NMEA"):
            return "carmen"
        first = line.split(",", 1)[0].strip()
        if NUMBER.fullmatch(first):
            return "simbad"
        raise GatewayError(f"{path}:{number}: {NOT_AN_INPUT} ('{first}' is neither a CARMEN message name nor a number)")
    raise GatewayError(f"{path}: empty file: {NOT_AN_INPUT}")


def load_readings(path: Path, options: InputOptions | None = None) -> list[LaserReading]:
    options = options or InputOptions()
    kind = input_kind(path)
    if kind == "bag":
        readings, skipped = pair(read_bag(path, options.bag), options.pairing)
        if skipped:
            log.warning("%s: %d scans before the first odometry left out", path, skipped)
        return readings
    if kind == "carmen":
        return read_carmen(path)
    if kind == "simbad":
        return read_simbad(path)
    try:
        return [f.reading for f in read_scan_file(path)]
    except WireFormatError as e:
        raise GatewayError(f"{path}: {e}") from None
