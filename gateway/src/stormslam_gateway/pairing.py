"""Pairs scans with odometry into LaserReadings.

"latest" (default): the latest odometry at or before the scan stamp; this reproduces the
original Freiburg CARMEN logs from their bags. "interpolate": linear in x, y and (shortest way)
theta between the odometry before and after the scan; after the last odometry, the last one.
Scans older than the first odometry have no odometry and are left out (counted).
"""

import numpy as np

from .bag import BagData
from .errors import GatewayError
from .geometry import normalize_angle
from .reading import LaserReading
from .wire import MAX_BEAMS

MODES = ("latest", "interpolate")


def pair(data: BagData, mode: str = "latest") -> tuple[list[LaserReading], int]:
    """(readings, number of scans left out for lack of odometry)."""
    if mode not in MODES:
        raise GatewayError(f"unknown pairing {mode!r} (choose {' or '.join(MODES)})")
    stamps, poses = data.odom_stamps, data.odom_poses
    unusable = ~np.isfinite(poses).all(axis=1)
    if unusable.any():  # NaN or inf odometry crashed the interpolation (found by test_fuzz_pairing.py)
        k = int(np.flatnonzero(unusable)[0])
        raise GatewayError(f"odometry from {data.odometry_source} at {stamps[k]:.6f} s is not finite: "
                           f"{tuple(float(v) for v in poses[k])}")
    out, skipped = [], 0
    for s in data.scans:
        i = int(np.searchsorted(stamps, s.stamp, side="right")) - 1
        if i < 0:
            skipped += 1
            continue
        if mode == "interpolate" and i + 1 < len(stamps) and stamps[i + 1] > stamps[i]:
            a = (s.stamp - stamps[i]) / (stamps[i + 1] - stamps[i])
            p, q = poses[i], poses[i + 1]
            odom = (float(p[0] + a * (q[0] - p[0])), float(p[1] + a * (q[1] - p[1])),
                    normalize_angle(float(p[2] + a * normalize_angle(float(q[2] - p[2])))))
        else:
            odom = (float(poses[i][0]), float(poses[i][1]), float(poses[i][2]))
        out.append(reading_of(s, odom, data.mounting))
    if not out:
        raise GatewayError(f"none of the {len(data.scans)} scans has odometry at or before its stamp "
                           f"(odometry from {data.odometry_source} starts at {stamps[0]:.6f} s)")
    return out, skipped


def reading_of(s, odom, mounting) -> LaserReading:
    """A LaserReading from a scan, its odometry and the mounting; a GatewayError when unusable."""
    n = len(s.ranges)
    if not 1 <= n <= MAX_BEAMS:
        raise GatewayError(f"scan at {s.stamp:.6f} s has {n} beams (allowed 1..{MAX_BEAMS})")
    if not (s.range_min >= 0 and s.range_max > s.range_min and np.isfinite(s.range_max)):
        raise GatewayError(f"scan at {s.stamp:.6f} s has unusable range limits {s.range_min}..{s.range_max}")
    if s.angle_increment == 0 or not np.isfinite(s.angle_min + s.angle_increment):
        raise GatewayError(f"scan at {s.stamp:.6f} s has unusable beam angles")
    return LaserReading(s.stamp, odom, mounting, float(s.angle_min), float(s.angle_increment),
                        float(s.range_min), float(s.range_max), s.ranges)
