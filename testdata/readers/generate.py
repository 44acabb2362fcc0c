"""Writes the shared reader vectors: small CARMEN and Simbad inputs and vectors.json, which
gives for each input either the readings a reader must return or the line of its error.

Run from the repository root:  .venv/bin/python testdata/readers/generate.py
The expected values are computed here from the values written, not by running a reader; the
Python readers (gateway/tests/test_readers.py) and the Java readers (slam-core
SharedReaderVectorsTest) must both reproduce them. See README.md for the rules.
"""

import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
vectors = []


def nearest_f32(token: str) -> np.float32:
    """The float32 nearest to the exact decimal (ties to even), by exact comparison of the
    candidates around the double nearest to it."""
    d = float(token)
    if not math.isfinite(d):
        return np.float32(d)
    exact = Fraction(token)
    top = Fraction(2**128 - 2**103)  # FLT_MAX + half an ulp: from there on, infinity
    if abs(exact) >= top:
        return np.float32(math.copysign(math.inf, d))
    f = np.float32(max(-3.4028234663852886e38, min(3.4028234663852886e38, d)))
    with np.errstate(over="ignore"):
        candidates = [np.nextafter(f, np.float32(-np.inf)), f, np.nextafter(f, np.float32(np.inf))]
    candidates = [c for c in candidates if math.isfinite(c)]
    return min(candidates, key=lambda c: (abs(Fraction(float(c)) - exact), int(c.view(np.uint32)) & 1))


def f32_bits(tokens) -> list[int]:
    return [int(nearest_f32(t).view(np.uint32)) for t in tokens]


def expect(stamp, odom, mount, amin, ainc, rmin, rmax, tokens) -> dict:
    return {"stamp": stamp, "odometry": list(odom), "mounting": list(mount), "angle_min": amin,
            "angle_increment": ainc, "range_min": rmin, "range_max": rmax,
            "beam_count": len(tokens), "ranges_bits": f32_bits(tokens)}


def flaser_angles(n):
    inc = math.pi if n == 1 else (math.pi / (n - 1) if n % 2 else math.pi / n)
    return (1 - n) / 2 * inc, inc


def flaser(tokens, odom, stamp):
    o = " ".join(str(v) for v in odom)
    return f"FLASER {len(tokens)} {' '.join(tokens)} {o} {o} {stamp} nohost 0.5"


def ranges(n, seed, scale=10.0):
    rng = np.random.default_rng(seed)
    return [f"{v:.2f}" for v in rng.uniform(0.3, scale, n)]


def valid(name, reader, lines, readings, description):
    (HERE / name).write_text("\n".join(lines) + "\n")
    vectors.append({"input": name, "reader": reader, "description": description, "readings": readings})


def invalid(name, reader, lines, line, description):
    (HERE / name).write_text("\n".join(lines) + "\n")
    vectors.append({"input": name, "reader": reader, "description": description, "error_line": line})


def main():
    # FLASER 180, no range PARAM: range_max = largest finite reading of the file
    r1, r2 = ranges(180, 1), ranges(180, 2)
    r2[10] = "49.5"
    a180 = flaser_angles(180)
    valid("flaser_180.clf", "carmen", [
        "# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp",
        "PARAM robot_use_laser on nohost 0",
        "PARAM robot_frontlaser_offset 0.0 nohost 0",
        "",
        "SYNC start nohost 0",
        "ODOM 0.5 -0.25 1.5 0 0 0 70.1 nohost 0.1",
        flaser(r1, (0.5, -0.25, 1.5), "70.2899"),
        "TRUEPOS 1 2 3 0.5 -0.25 1.5 70.3 nohost 0.3",
        "RLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 70.3 nohost 0.3",
        "NMEA-GGA 1 2 3 4 5 6 7 8 9 10 11 12 13 70.3 nohost 0.3",
        "SOMETHINGNEW 1 2 3",
        "   # an indented comment",
        flaser(r2, (0.75, -0.125, -3.0), "70.4104"),
    ], [expect(70.2899, (0.5, -0.25, 1.5), (0, 0, 0), *a180, 0.0, 49.5, r1),
        expect(70.4104, (0.75, -0.125, -3.0), (0, 0, 0), *a180, 0.0, 49.5, r2)],
        "two FLASER 180 among skipped messages; range limit from the largest reading")

    r = ranges(181, 3, 40.0)
    valid("flaser_181.clf", "carmen", [
        "PARAM laser_front_laser_max_range 30.0 nohost 0",
        "PARAM robot_frontlaser_offset 0.15 nohost 0",
        flaser(r, (1.0, 2.0, 0.25), "12.0"),
    ], [expect(12.0, (1.0, 2.0, 0.25), (0.15, 0.0, 0.0), *flaser_angles(181), 0.0, 30.0, r)],
        "FLASER 181 with laser_front_laser_max_range and a laser offset; ranges beyond the limit kept")

    r = ranges(360, 4, 80.0)
    r[0], r[1], r[2], r[3], r[4] = "nan", "inf", "-inf", "1.5e1", "-1.0"
    valid("flaser_360.clf", "carmen", [
        "PARAM robot_front_laser_max 80.0 nohost 0",
        flaser(r, (-1.0, 0.0, 3.0), "5.5"),
    ], [expect(5.5, (-1.0, 0.0, 3.0), (0, 0, 0), *flaser_angles(360), 0.0, 80.0, r)],
        "FLASER 360 with robot_front_laser_max; nan, inf, -inf, exponent and negative ranges kept raw")

    laser, robot = (1.2, 0.4, 0.6), (1.0, 0.5, 0.5)
    c, s = math.cos(robot[2]), math.sin(robot[2])
    dx, dy = laser[0] - robot[0], laser[1] - robot[1]
    mount = (c * dx + s * dy, -s * dx + c * dy, laser[2] - robot[2])
    r = ["1.0", "2.5", "nan", "30.0", "4.25"]
    fields = ["ROBOTLASER1", "0", "-1.5", "3.0", "0.75", "30.0", "0.01", "0", "5", *r, "2", "7", "8",
              *map(str, laser), *map(str, robot), "0.1", "0.2", "0.3", "0.4", "0.5", "99.5", "nohost", "0.5"]
    valid("robotlaser1.clf", "carmen", [" ".join(fields)],
          [expect(99.5, robot, mount, -1.5, 0.75, 0.0, 30.0, r)],
          "ROBOTLASER1: own angles and range limit; mounting = laser pose ⊖ robot pose "
          "(compare mounting within 1e-12)")

    halfway = ["1.0000000596046447753906251", "1.000000059604644775390625", "1.0000000596046447753906249",
               "-1.0000000596046447753906251", "0.1", "3.4028235677973366e38", "3.5e38", "1e-46",
               "7.00649232162409e-46", "7.006492321624085e-46"]
    valid("flaser_rounding.clf", "carmen", ["PARAM robot_front_laser_max 10 nohost 0",
                                            flaser(halfway, (0.0, 0.0, 0.0), "1.0")],
          [expect(1.0, (0, 0, 0), (0, 0, 0), *flaser_angles(len(halfway)), 0.0, 10.0, halfway)],
          "ranges rounded once, straight to the nearest float32 (a double first would round "
          "1.0000000596046447753906251 down to 1.0; the expected bits are Java 17's Float.parseFloat), "
          "FLT_MAX just below the overflow threshold, overflow to inf, underflow to 0 or the least subnormal")

    one = ["2.5"]
    valid("flaser_1.clf", "carmen", [flaser(one, (1.0, 1.0, 0.0), "3.0")],
          [expect(3.0, (1.0, 1.0, 0.0), (0, 0, 0), 0.0, math.pi, 0.0, 2.5, one)],
          "FLASER with one beam: increment π, angle_min 0.0 (not -0.0)")

    lines, readings = [], []
    for i, (amin, amax, inc, n) in enumerate(((-1.0, 1.0, 0.5, 5), (-1.0, 1.0, 0.5, 4), (-1.5, 1.5, 0.75, 4))):
        r = [f"{1 + 0.5 * k + i:.2f}" for k in range(n)]
        odom = (0.1 * i, -0.2 * i, 0.05 * i)
        lines.append(" " + ", ".join(map(str, (100.0, 0.1, amin, amax, inc, *odom, *r))))
        if i == 1:
            lines.append("")
        readings.append(expect(float(i), odom, (0, 0, 0), amin, inc, 0.1, 100.0, r))
    valid("simbad_small.txt", "simbad", lines, readings,
          "three Simbad lines, blanks around fields, a blank line (not counted); beam count = "
          "span/increment + 1 or = span/increment; stamp = reading index")

    good = flaser(ranges(180, 5), (0, 0, 0), "1.0")
    invalid("bad_flaser_short.clf", "carmen", ["# fine", good, " ".join(good.split()[:150])], 3,
            "a FLASER line cut short")
    bad = good.split()
    bad[7] = "abc"
    invalid("bad_flaser_number.clf", "carmen", [good, " ".join(bad)], 2, "a range that is not a number")
    bad = good.split()
    bad[7] = "1.0f"
    invalid("bad_flaser_suffix.clf", "carmen", [" ".join(bad)], 1, "a range with a Java float suffix (not a number here)")
    invalid("bad_flaser_count.clf", "carmen", ["FLASER x 1 2 3"], 1, "a beam count that is not a count")
    invalid("bad_odom.clf", "carmen", [good, "ODOM 1 2 3 0 0"], 2, "an ODOM line with too few fields")
    invalid("bad_robotlaser1.clf", "carmen", [" ".join(fields[:-4])], 1, "a ROBOTLASER1 line cut short")
    invalid("bad_param_range.clf", "carmen", ["# a limit must be positive", "PARAM robot_front_laser_max 0 nohost 0", good],
            2, "a range limit PARAM of 0")
    invalid("bad_unknown_format.txt", "simbad", ["hello, world"], 1, "a Simbad line whose first field is not a number")
    invalid("bad_simbad_count.txt", "simbad", [lines[0], "100.0,0.1,-1.0,1.0,0.5,0,0,0,1,2,3"], 2,
            "3 ranges where 4 or 5 are needed")
    invalid("bad_simbad_number.txt", "simbad", ["100.0,0.1,-1.0,1.0,0.5,0,zero,0,1,2,3,4,5"], 1,
            "a non-numeric odometry field")

    (HERE / "vectors.json").write_text(json.dumps({"vectors": vectors}, indent=1, ensure_ascii=False) + "\n")


if __name__ == "__main__":
    main()
