"""Opens any supported input as a list of LaserReadings, recognised by content (as slam-core's
LogReaders does, docs/input-formats.md): a ROS2 bag directory or a file that starts like a ROS1
bag, mcap or sqlite3 file; a wire-format scan file (magic SSLM); a CARMEN log (first non-blank
line starts with `#` or a CARMEN message name); a Simbad CSV (first field a number)."""

import logging
from dataclasses import dataclass, field
from pathlib import Path

from .bag import BagOptions, is_bag, read_bag
from .carmen import read_carmen
from .errors import GatewayError
from .pairing import pair
from .reading import LaserReading
from .simbad import read_simbad
from .textlog import NUMBER
from .wire import MAGIC, WireFormatError, read_scan_file

log = logging.getLogger(__name__)

CARMEN_MESSAGES = {"FLASER", "ROBOTLASER1", "ODOM", "PARAM", "SYNC", "TRUEPOS", "RLASER"}


@dataclass
class InputOptions:
    bag: BagOptions = field(default_factory=BagOptions)
    pairing: str = "latest"


def input_kind(path: Path) -> str:
    """"bag", "wire", "carmen" or "simbad"; a GatewayError for anything else."""
    if not path.exists():
        raise GatewayError(f"{path}: no such file or directory")
    head = b""
    if path.is_file():
        with open(path, "rb") as f:
            head = f.read(16)
    if is_bag(path, head):
        return "bag"
    if head.startswith(MAGIC):
        return "wire"
    with open(path, encoding="utf-8", errors="replace") as f:
        first = next((line for line in f if line.strip()), "")
    words = first.split()
    if words and (words[0].startswith("#") or words[0] in CARMEN_MESSAGES or words[0].startswith("NMEA")):
        return "carmen"
    if NUMBER.fullmatch(first.split(",")[0].strip()):
        return "simbad"
    raise GatewayError(f"{path}: unknown input type (expected a ROS1/ROS2 bag, a wire scan file, "
                       f"a CARMEN log or a Simbad CSV)")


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
