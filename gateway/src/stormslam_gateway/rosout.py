"""The optional output ROS bag of replay (ROS2, mcap storage; opens in Foxglove, or in rviz via
`ros2 bag play`): per reading the scan (`/scan`, frame `laser`), the best pose
(`/pose`, geometry_msgs/PoseWithCovarianceStamped in `map`), tf `map→odom` and `odom→base_link`;
tf_static `base_link→laser`; and the last map (`/map`, nav_msgs/OccupancyGrid) at the last stamp."""

import math
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from .errors import GatewayError
from .geometry import ZERO, Pose, ominus, oplus, yaw_to_quaternion
from .reading import LaserReading
from .wire import MapReply

STORE = get_typestore(Stores.ROS2_HUMBLE)
T = STORE.types


def _time(t: float):
    sec = math.floor(t)
    nsec = min(int(round((t - sec) * 1e9)), 999_999_999)
    return T["builtin_interfaces/msg/Time"](sec=int(sec), nanosec=nsec)


def _header(t: float, frame: str):
    return T["std_msgs/msg/Header"](stamp=_time(t), frame_id=frame)


def _pose_msg(p: Pose):
    qx, qy, qz, qw = yaw_to_quaternion(p[2])
    return T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=p[0], y=p[1], z=0.0),
                                       orientation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw))


def transform_msg(t: float, parent: str, child: str, p: Pose):
    qx, qy, qz, qw = yaw_to_quaternion(p[2])
    tr = T["geometry_msgs/msg/Transform"](translation=T["geometry_msgs/msg/Vector3"](x=p[0], y=p[1], z=0.0),
                                          rotation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw))
    return T["geometry_msgs/msg/TransformStamped"](header=_header(t, parent), child_frame_id=child, transform=tr)


def tf_msg(*transforms):
    return T["tf2_msgs/msg/TFMessage"](transforms=list(transforms))


def _covariance6(cov3) -> np.ndarray:
    """(x, y, θ) 3×3 into ROS's 6×6 (x, y, z, roll, pitch, yaw), row-major."""
    out = np.zeros(36)
    idx = (0, 1, 5)
    for i in range(3):
        for j in range(3):
            out[6 * idx[i] + idx[j]] = cov3[3 * i + j]
    return out


def _scan(r: LaserReading):
    last = r.angle_min + (r.beam_count - 1) * r.angle_increment
    return T["sensor_msgs/msg/LaserScan"](
        header=_header(r.stamp, "laser"), angle_min=r.angle_min, angle_max=last,
        angle_increment=r.angle_increment, time_increment=0.0, scan_time=0.0, range_min=r.range_min,
        range_max=r.range_max, ranges=r.ranges, intensities=np.zeros(0, dtype=np.float32))


def grid_msg(t: float, m: MapReply):
    info = T["nav_msgs/msg/MapMetaData"](map_load_time=_time(t), resolution=m.resolution, width=m.width,
                                         height=m.height, origin=_pose_msg((m.origin_x, m.origin_y, 0.0)))
    return T["nav_msgs/msg/OccupancyGrid"](header=_header(t, "map"), info=info, data=m.cells)


def write_ros_bag(path: Path, readings: list[LaserReading], poses: list[Pose],
                  covariances: dict[int, tuple], last_map: MapReply | None) -> None:
    if path.exists():
        raise GatewayError(f"{path} exists: the output bag must be a new path")
    with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as w:
        def conn(topic, msgtype):
            return w.add_connection(topic, msgtype, typestore=STORE)
        c_scan, c_pose = conn("/scan", "sensor_msgs/msg/LaserScan"), conn("/pose", "geometry_msgs/msg/PoseWithCovarianceStamped")
        c_tf, c_static = conn("/tf", "tf2_msgs/msg/TFMessage"), conn("/tf_static", "tf2_msgs/msg/TFMessage")
        c_map = conn("/map", "nav_msgs/msg/OccupancyGrid")

        def put(c, t, msg):
            w.write(c, int(round(t * 1e9)), STORE.serialize_cdr(msg, c.msgtype))

        t0 = readings[0].stamp
        put(c_static, t0, tf_msg(transform_msg(t0, "base_link", "laser", readings[0].mounting)))
        zero_cov = (0.0,) * 9
        for i, (r, p) in enumerate(zip(readings, poses, strict=True)):
            map_to_odom = oplus(p, ominus(ZERO, r.odometry))  # (map→odom) ⊕ odometry = pose
            put(c_tf, r.stamp, tf_msg(transform_msg(r.stamp, "map", "odom", map_to_odom),
                                   transform_msg(r.stamp, "odom", "base_link", r.odometry)))
            put(c_scan, r.stamp, _scan(r))
            pwc = T["geometry_msgs/msg/PoseWithCovariance"](pose=_pose_msg(p), covariance=_covariance6(covariances.get(i, zero_cov)))
            put(c_pose, r.stamp, T["geometry_msgs/msg/PoseWithCovarianceStamped"](header=_header(r.stamp, "map"), pose=pwc))
        if last_map is not None:
            put(c_map, readings[-1].stamp, grid_msg(readings[-1].stamp, last_map))

