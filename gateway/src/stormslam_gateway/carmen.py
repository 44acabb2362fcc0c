"""CARMEN logs: read FLASER / ROBOTLASER1 readings (slam-core CarmenLogReader semantics), write
FLASER or ROBOTLASER1 logs.

Reading rules (docs/input-formats.md, testdata/readers/README.md): FLASER's odometry triple is
the reading's pose and its beam angles are implied by n (increment π/(n−1) for odd n, π/n for
even n, π for n = 1; symmetric about 0); ROBOTLASER1 carries its own angles, range limit and laser pose. ODOM is checked but is not a
reading; PARAM, SYNC, TRUEPOS, RLASER, NMEA*, comments, blank lines and unknown messages are
skipped. The range limit of FLASER readings is PARAM robot_front_laser_max (or
laser_front_laser_max_range), else the largest finite range in the file; PARAM
robot_frontlaser_offset d mounts the laser at (d, 0, 0). PARAMs apply to the whole file.
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from .errors import GatewayError
from .geometry import ominus, oplus
from .reading import LaserReading
from .textlog import Line, LogFormatError, check_count

RANGE_MAX_PARAMS = ("robot_front_laser_max", "laser_front_laser_max_range")
OFFSET_PARAM = "robot_frontlaser_offset"
_ODOM_FIELDS = 10  # ODOM x y θ tv rv accel ipc_ts host logger_ts


def flaser_angles(n: int) -> tuple[float, float]:
    """(angle_min, angle_increment) that a FLASER line of n beams implies."""
    increment = math.pi if n == 1 else (math.pi / (n - 1) if n % 2 else math.pi / n)
    return (1 - n) / 2 * increment, increment  # (1 - n) / 2 is exact; 0.0, not -0.0, for n = 1


def read_carmen(path: Path) -> list[LaserReading]:
    readings: list[tuple[str, LaserReading]] = []
    range_max = None
    offset = 0.0
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, text in enumerate(f, start=1):
            fields = text.split()
            if not fields or fields[0].startswith("#"):
                continue
            line = Line(path, number, fields)
            kind = fields[0]
            if kind == "FLASER":
                readings.append(("FLASER", _flaser(line)))
            elif kind == "ROBOTLASER1":
                readings.append(("ROBOTLASER1", _robotlaser1(line)))
            elif kind == "ODOM":
                _check_odom(line)
            elif kind == "PARAM" and len(fields) >= 3:
                if fields[1] in RANGE_MAX_PARAMS:
                    range_max = line.finite_at(2, fields[1])
                    if not range_max > 0:
                        raise line.error(f"{fields[1]} must be positive: {fields[2]}")
                elif fields[1] == OFFSET_PARAM:
                    offset = line.finite_at(2, fields[1])
    if range_max is None:
        finite = [float(np.max(r.ranges[np.isfinite(r.ranges)], initial=0.0))
                  for k, r in readings if k == "FLASER"]
        range_max = max(finite, default=0.0)
    out = []
    for kind, r in readings:
        if kind == "FLASER":
            if not range_max > 0:
                raise LogFormatError(path, None, "no range limit: no PARAM robot_front_laser_max and no positive range")
            r = replace(r, range_max=range_max, mounting=(offset, 0.0, 0.0))
        out.append(r)
    return out


def _flaser(line: Line) -> LaserReading:
    if len(line.fields) < 2:
        raise line.error("FLASER without a beam count")
    n = line.int_at(1, "beam count")
    check_count(line, n)
    if len(line.fields) != 2 + n + 9:
        raise line.error(f"FLASER with {n} beams needs {2 + n + 9} fields, has {len(line.fields)}")
    ranges = line.ranges(2, n)
    base = 2 + n
    for k, what in enumerate(("x", "y", "theta")):
        line.number_at(base + k, what)
    odometry = tuple(line.finite_at(base + 3 + k, what) for k, what in enumerate(("odom_x", "odom_y", "odom_theta")))
    stamp = line.finite_at(base + 6, "ipc_timestamp")
    line.number_at(base + 8, "logger_timestamp")
    angle_min, increment = flaser_angles(n)
    return LaserReading(stamp, odometry, (0.0, 0.0, 0.0), angle_min, increment, 0.0, 0.0, ranges)


def _robotlaser1(line: Line) -> LaserReading:
    f = line.fields
    if len(f) < 9:
        raise line.error(f"ROBOTLASER1 needs at least 9 fields, has {len(f)}")
    for i, w in ((1, "laser type"), (3, "fov"), (6, "accuracy"), (7, "remission mode")):
        line.number_at(i, w)
    start, res, max_range = (line.finite_at(i, w) for i, w in ((2, "start_angle"), (4, "resolution"), (5, "max_range")))
    n = line.int_at(8, "beam count")
    check_count(line, n)
    if len(f) < 9 + n + 1:
        raise line.error(f"ROBOTLASER1 ends inside its {n} ranges")
    ranges = line.ranges(9, n)
    nrem = line.int_at(9 + n, "remission count")
    check_count(line, nrem, "remission count", minimum=0)
    base = 10 + n + nrem
    if len(f) != base + 14:
        raise line.error(f"ROBOTLASER1 with {n} ranges and {nrem} remissions needs {base + 14} fields, has {len(f)}")
    for k in range(nrem):
        line.number_at(10 + n + k, f"remission {k}")
    laser = tuple(line.finite_at(base + k, w) for k, w in enumerate(("laser_x", "laser_y", "laser_theta")))
    robot = tuple(line.finite_at(base + 3 + k, w) for k, w in enumerate(("robot_x", "robot_y", "robot_theta")))
    for k, w in enumerate(("tv", "rv", "forward_safety_dist", "side_safety_dist", "turn_axis")):
        line.number_at(base + 6 + k, w)
    stamp = line.finite_at(base + 11, "ipc_timestamp")
    line.number_at(base + 13, "logger_timestamp")
    if res == 0 or not max_range > 0:
        raise line.error(f"bad laser geometry: resolution {res}, max_range {max_range}")
    return LaserReading(stamp, robot, ominus(laser, robot), start, res, 0.0, max_range, ranges)


def _check_odom(line: Line) -> None:
    if len(line.fields) != _ODOM_FIELDS:
        raise line.error(f"ODOM needs {_ODOM_FIELDS} fields, has {len(line.fields)}")
    for k, w in enumerate(("x", "y", "theta", "tv", "rv", "accel", "ipc_timestamp")):
        line.number_at(1 + k, w)
    line.number_at(9, "logger_timestamp")


# ---------------------------------------------------------------- writing

def _fmt(v: float) -> str:
    """Shortest decimal that reads back to the same double (nan, inf, -inf as such)."""
    return np.format_float_positional(float(v), unique=True, trim="-")


def _ranges_text(r: LaserReading) -> str:
    """Each float32 range as the shortest decimal that reads back to the same float32."""
    return " ".join(np.format_float_positional(v, unique=True, trim="-") for v in r.ranges)


def fits_flaser(r: LaserReading) -> bool:
    """Whether FLASER's implied geometry reproduces this reading's beams (first and last beam
    within 1e-4 rad, laser on the robot's x axis facing forward)."""
    angle_min, increment = flaser_angles(r.beam_count)
    last = r.angle_min + (r.beam_count - 1) * r.angle_increment
    return (abs(r.angle_min - angle_min) < 1e-4
            and abs(last - (angle_min + (r.beam_count - 1) * increment)) < 1e-4
            and r.mounting[1] == 0 and r.mounting[2] == 0)


def write_carmen(path: Path, readings: list[LaserReading], message: str = "auto",
                 comment: str = "written by stormslam convert") -> str:
    """Writes ODOM + FLASER lines or ROBOTLASER1 lines (which keep every angle, range limit and
    mounting). message "auto" takes FLASER when every reading fits its implied geometry with one
    range limit and mounting; "FLASER" forces it (beam angles then follow FLASER's convention).
    The first line is `# comment`. Returns the message type used."""
    uniform = len({(r.range_max, r.mounting) for r in readings}) <= 1
    if message == "auto":
        flaser = uniform and all(fits_flaser(r) for r in readings)
    else:
        flaser = message == "FLASER"
        if flaser and not uniform:
            raise GatewayError("FLASER needs one range limit and one laser mounting for the whole log")
    with open(path, "w", encoding="utf-8") as out:
        out.write(f"# {comment}\n")
        if flaser and readings:
            out.write(f"PARAM robot_front_laser_max {_fmt(readings[0].range_max)} nohost 0\n")
            out.write(f"PARAM {OFFSET_PARAM} {_fmt(readings[0].mounting[0])} nohost 0\n")
        for r in readings:
            ox, oy, ot = (_fmt(v) for v in r.odometry)
            stamp = _fmt(r.stamp)
            if flaser:
                out.write(f"ODOM {ox} {oy} {ot} 0 0 0 {stamp} nohost {stamp}\n")
                out.write(f"FLASER {r.beam_count} {_ranges_text(r)} {ox} {oy} {ot} {ox} {oy} {ot} "
                          f"{stamp} nohost {stamp}\n")
            else:
                laser = oplus(r.odometry, r.mounting)
                fov = abs(r.angle_increment) * (r.beam_count - 1)
                out.write(f"ROBOTLASER1 0 {_fmt(r.angle_min)} {_fmt(fov)} {_fmt(r.angle_increment)} "
                          f"{_fmt(r.range_max)} 0.01 0 {r.beam_count} {_ranges_text(r)} 0 "
                          f"{' '.join(_fmt(v) for v in laser)} {ox} {oy} {ot} 0 0 0 0 0 "
                          f"{stamp} nohost {stamp}\n")
    return "FLASER" if flaser else "ROBOTLASER1"

