"""LaserReading: one scan with the robot's odometry pose at the scan's time (slam-core's type)."""

from dataclasses import dataclass

import numpy as np

from .geometry import Pose


@dataclass(frozen=True, eq=False)
class LaserReading:
    """Beam i points at angle_min + i·angle_increment in the laser frame, which sits at
    `mounting` in the robot frame. Ranges are float32 (as on the wire and in slam-core), stored
    raw: NaN, inf and out-of-limit values are kept for the filter to classify."""

    stamp: float
    odometry: Pose
    mounting: Pose
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: np.ndarray  # float32, one per beam

    @property
    def beam_count(self) -> int:
        return len(self.ranges)

    def same_as(self, other: "LaserReading") -> bool:
        """Field-wise equality with ranges compared bit for bit (NaN equals NaN)."""
        return (
            (self.stamp, self.odometry, self.mounting, self.angle_min, self.angle_increment,
             self.range_min, self.range_max)
            == (other.stamp, other.odometry, other.mounting, other.angle_min,
                other.angle_increment, other.range_min, other.range_max)
            and self.ranges.dtype == other.ranges.dtype == np.float32
            and self.ranges.tobytes() == other.ranges.tobytes()
        )
