"""Opens any supported input as a list of LaserReadings: a ROS1/ROS2 bag, a CARMEN log, a Simbad
CSV or a wire-format scan file (chosen by suffix, or a directory for a ROS2 bag)."""

import logging
from dataclasses import dataclass
from pathlib import Path

from .bag import BagOptions, is_bag, read_bag
from .carmen import read_carmen
from .errors import GatewayError
from .pairing import pair
from .reading import LaserReading
from .simbad import read_simbad
from .wire import WireFormatError, read_scan_file

log = logging.getLogger(__name__)

CARMEN_SUFFIXES = (".clf", ".log", ".carmen")
SIMBAD_SUFFIXES = (".txt", ".csv")
WIRE_SUFFIXES = (".bin", ".sslm")


@dataclass
class InputOptions:
    bag: BagOptions
    pairing: str = "latest"


def load_readings(path: Path, options: InputOptions | None = None) -> list[LaserReading]:
    options = options or InputOptions(BagOptions())
    if not path.exists():
        raise GatewayError(f"{path}: no such file or directory")
    if is_bag(path):
        data = read_bag(path, options.bag)
        readings, skipped = pair(data, options.pairing)
        if skipped:
            log.warning("%s: %d scans before the first odometry left out", path, skipped)
        return readings
    suffix = path.suffix.lower()
    if suffix in CARMEN_SUFFIXES:
        return read_carmen(path)
    if suffix in SIMBAD_SUFFIXES:
        return read_simbad(path)
    if suffix in WIRE_SUFFIXES:
        try:
            return [f.reading for f in read_scan_file(path)]
        except WireFormatError as e:
            raise GatewayError(f"{path}: {e}") from None
    raise GatewayError(f"{path}: unknown input type (expected a ROS bag (.bag, .mcap, .db3 or a ROS2 bag "
                       f"directory), a CARMEN log {CARMEN_SUFFIXES}, a Simbad CSV {SIMBAD_SUFFIXES} "
                       f"or a wire scan file {WIRE_SUFFIXES})")
