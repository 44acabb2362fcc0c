"""Simbad simulator CSV (slam-core SimbadCsvReader semantics): one reading per line,
`range_max, range_min, angle_min, angle_max, angle_increment, x, y, θ, r1..rn`; the stamp is the
reading's 0-based index (blank lines are skipped and not counted); the laser sits at the
robot's origin."""

from pathlib import Path

from .reading import LaserReading
from .textlog import Line, check_count

_HEADER = ("range_max", "range_min", "angle_min", "angle_max", "angle_increment", "x", "y", "theta")


def read_simbad(path: Path) -> list[LaserReading]:
    out = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for index, text in enumerate(f):
            if not text.strip():
                continue
            line = Line(path, index + 1, [t.strip() for t in text.split(",")])
            if len(line.fields) < len(_HEADER) + 1:
                raise line.error(f"needs {len(_HEADER)} header fields and at least one range, has {len(line.fields)}")
            rmax, rmin, amin, amax, inc, x, y, th = (line.finite_at(i, w) for i, w in enumerate(_HEADER))
            n = len(line.fields) - len(_HEADER)
            check_count(line, n)
            if inc == 0 or n - round((amax - amin) / inc) not in (0, 1):
                raise line.error(f"{n} ranges do not fit angles {amin}..{amax} by {inc}")
            if not (rmin >= 0 and rmax > rmin):
                raise line.error(f"bad range limits: range_min {rmin}, range_max {rmax}")
            out.append(LaserReading(float(len(out)), (x, y, th), (0.0, 0.0, 0.0), amin, inc, rmin, rmax,
                                    line.ranges(len(_HEADER), n)))
    return out
