"""`--foxglove [PORT]`: the session over the Foxglove WebSocket protocol (the `foxglove-sdk`
package), with Foxglove's standard schemas, on the topics of the output bag (rosout.py):
`/map` (Grid, one int8 field `occupancy`, −1 unknown … 100), `/pose` (PoseInFrame in `map`),
`/trajectory` (PosesInFrame: the newest smoothed trajectory), `/scan` (LaserScan in `laser`),
`/tf` (FrameTransforms map→odom, odom→base_link) and `/tf_static` (base_link→laser).
Timestamps are the readings' stamps. A user opens Foxglove and connects to ws://HOST:PORT."""

import math
import time

import foxglove
from foxglove import channels
from foxglove import messages as fm

from .errors import GatewayError
from .geometry import ZERO, Pose, ominus, oplus, yaw_to_quaternion
from .reading import LaserReading
from .wire import MapReply

MAP_PERIOD_S = 1.0  # at most one map a second (the newest wins), as on the live page


def _time(t: float) -> fm.Timestamp:
    sec = math.floor(t)
    return fm.Timestamp(int(sec), min(int(round((t - sec) * 1e9)), 999_999_999))


def _pose(p: Pose) -> fm.Pose:
    qx, qy, qz, qw = yaw_to_quaternion(p[2])
    return fm.Pose(position=fm.Vector3(x=p[0], y=p[1], z=0.0),
                   orientation=fm.Quaternion(x=qx, y=qy, z=qz, w=qw))


def _transform(t: float, parent: str, child: str, p: Pose) -> fm.FrameTransform:
    qx, qy, qz, qw = yaw_to_quaternion(p[2])
    return fm.FrameTransform(timestamp=_time(t), parent_frame_id=parent, child_frame_id=child,
                             translation=fm.Vector3(x=p[0], y=p[1], z=0.0),
                             rotation=fm.Quaternion(x=qx, y=qy, z=qz, w=qw))


class FoxgloveFeed:
    """A Foxglove WebSocket server fed like the live page's LiveFeed (same calls)."""

    def __init__(self, host: str = "127.0.0.1", port: int = 8765, name: str = "stormslam"):
        self.context = foxglove.Context()
        try:
            self.server = foxglove.start_server(name=name, host=host, port=port, context=self.context)
        except Exception as e:  # the SDK reports a port in use as a generic error
            raise GatewayError(f"--foxglove {host}:{port}: cannot listen: {e}") from None
        c = self.context
        self.map_channel = channels.GridChannel("/map", context=c)
        self.pose_channel = channels.PoseInFrameChannel("/pose", context=c)
        self.trajectory_channel = channels.PosesInFrameChannel("/trajectory", context=c)
        self.scan_channel = channels.LaserScanChannel("/scan", context=c)
        self.tf_channel = channels.FrameTransformsChannel("/tf", context=c)
        self.static_channel = channels.FrameTransformsChannel("/tf_static", context=c)
        self.stamp = 0.0
        self.mounting: Pose | None = None
        self.pending_map: MapReply | None = None
        self.map_sent_at = -math.inf

    @property
    def port(self) -> int:
        return self.server.port

    def pose(self, sequence: int, step: int, pose: Pose, covariance, trace: dict,
             reading: LaserReading, counts: dict) -> None:
        t = self.stamp = reading.stamp
        if self.mounting != reading.mounting:
            self.mounting = reading.mounting
            self.static_channel.log(fm.FrameTransforms(
                transforms=[_transform(t, "base_link", "laser", reading.mounting)]))
        map_to_odom = oplus(pose, ominus(ZERO, reading.odometry))  # (map→odom) ⊕ odometry = pose
        self.tf_channel.log(fm.FrameTransforms(transforms=[
            _transform(t, "map", "odom", map_to_odom), _transform(t, "odom", "base_link", reading.odometry)]))
        self.pose_channel.log(fm.PoseInFrame(timestamp=_time(t), frame_id="map", pose=_pose(pose)))
        last = reading.angle_min + (reading.beam_count - 1) * reading.angle_increment
        self.scan_channel.log(fm.LaserScan(timestamp=_time(t), frame_id="laser", pose=_pose(ZERO),
                                           start_angle=reading.angle_min, end_angle=last,
                                           ranges=reading.ranges.astype(float).tolist()))
        self.flush()

    def map(self, m: MapReply) -> None:
        self.pending_map = m
        self.flush()

    def trajectory(self, poses) -> None:
        self.trajectory_channel.log(fm.PosesInFrame(timestamp=_time(self.stamp), frame_id="map",
                                                    poses=[_pose(tuple(p)) for p in poses]))

    def flush(self, force: bool = False) -> None:
        now = time.monotonic()
        if self.pending_map is None or not (force or now - self.map_sent_at >= MAP_PERIOD_S):
            return
        m, self.pending_map, self.map_sent_at = self.pending_map, None, now
        self.map_channel.log(fm.Grid(
            timestamp=_time(self.stamp), frame_id="map", pose=_pose((m.origin_x, m.origin_y, 0.0)),
            column_count=m.width, cell_size=fm.Vector2(x=m.resolution, y=m.resolution),
            row_stride=m.width, cell_stride=1,
            fields=[fm.PackedElementField(name="occupancy", offset=0, type=fm.PackedElementFieldNumericType.Int8)],
            data=m.cells.tobytes()))

    def close(self) -> None:
        self.server.stop()
