"""Rigid 2-D poses as (x, y, theta) tuples, with the same operators as slam-core's Pose2D."""

import math

Pose = tuple[float, float, float]
ZERO: Pose = (0.0, 0.0, 0.0)


def normalize_angle(a: float) -> float:
    """Wraps an angle into [-pi, pi)."""
    if -math.pi <= a < math.pi:
        return a
    w = a - 2 * math.pi * math.floor((a + math.pi) / (2 * math.pi))
    return w - 2 * math.pi if w >= math.pi else w


def oplus(p: Pose, d: Pose) -> Pose:
    """p ⊕ d: the motion d, given in p's frame, applied to p."""
    c, s = math.cos(p[2]), math.sin(p[2])
    return (p[0] + c * d[0] - s * d[1], p[1] + s * d[0] + c * d[1], normalize_angle(p[2] + d[2]))


def ominus(p: Pose, base: Pose) -> Pose:
    """p ⊖ base: p expressed in the frame of base (so base ⊕ result = p)."""
    c, s = math.cos(base[2]), math.sin(base[2])
    dx, dy = p[0] - base[0], p[1] - base[1]
    return (c * dx + s * dy, -s * dx + c * dy, normalize_angle(p[2] - base[2]))


def yaw_of(x: float, y: float, z: float, w: float) -> float:
    """Heading (rotation about z) of a unit quaternion."""
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def rotation_matrix(x: float, y: float, z: float, w: float) -> list[list[float]]:
    """3×3 rotation matrix (rows) of a quaternion, normalised first."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def yaw_to_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by yaw about z."""
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)
