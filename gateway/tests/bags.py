"""Test helper: writes small synthetic ROS1 and ROS2 bags with rosbags."""

import math
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_typestore

STORE2 = get_typestore(Stores.ROS2_HUMBLE)
STORE1 = get_typestore(Stores.ROS1_NOETIC)


def _types(store):
    return store.types


def header(store, t: float, frame: str):
    T = _types(store)
    sec = int(math.floor(t))
    return T["std_msgs/msg/Header"](
        **({"seq": 0} if "seq" in T["std_msgs/msg/Header"].__dataclass_fields__ else {}),
        stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=int(round((t - sec) * 1e9))), frame_id=frame)


def quat(store, yaw=0.0, roll=0.0):
    # roll about x first, then yaw about z: q = q_yaw * q_roll
    cr, sr, cy, sy = math.cos(roll / 2), math.sin(roll / 2), math.cos(yaw / 2), math.sin(yaw / 2)
    return _types(store)["geometry_msgs/msg/Quaternion"](x=cy * sr, y=sy * sr, z=sy * cr, w=cy * cr)


def scan_msg(store, t, ranges, angle_min=-math.pi / 2, inc=math.pi / 4, frame="laser"):
    return _types(store)["sensor_msgs/msg/LaserScan"](
        header=header(store, t, frame), angle_min=angle_min, angle_max=angle_min + inc * (len(ranges) - 1),
        angle_increment=inc, time_increment=0.0, scan_time=0.0, range_min=0.1, range_max=20.0,
        ranges=np.asarray(ranges, dtype=np.float32), intensities=np.zeros(0, dtype=np.float32))


def odom_msg(store, t, x, y, yaw):
    T = _types(store)
    pose = T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0), orientation=quat(store, yaw))
    twist = T["geometry_msgs/msg/Twist"](linear=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                                         angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0))
    return T["nav_msgs/msg/Odometry"](
        header=header(store, t, "odom"), child_frame_id="base_link",
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)))


def tf_msg(store, t, parent, child, x, y, yaw=0.0, roll=0.0):
    T = _types(store)
    tr = T["geometry_msgs/msg/Transform"](translation=T["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0),
                                          rotation=quat(store, yaw, roll))
    return T["tf2_msgs/msg/TFMessage"](transforms=[
        T["geometry_msgs/msg/TransformStamped"](header=header(store, t, parent), child_frame_id=child, transform=tr)])


def write_ros2(path: Path, storage: str, *, odometry="topic", mount=(0.2, 0.0, 0.0, 0.0), n_scans=5,
               scan_topic="/scan", first_scan=1.0, angle_min=-math.pi / 2):
    """Odometry every 0.1 s from t=1.0 (x = t, y = 0, yaw = 0.1·t), scans every 0.25 s from
    first_scan; odometry from a topic or tf; static tf base_link→laser (x, y, yaw, roll)."""
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer2(path, version=8, storage_plugin=plugin) as w:
        c_scan = w.add_connection(scan_topic, "sensor_msgs/msg/LaserScan", typestore=STORE2)
        c_tf = w.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=STORE2)
        c_static = w.add_connection("/tf_static", "tf2_msgs/msg/TFMessage", typestore=STORE2)
        c_odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=STORE2) if odometry == "topic" else None
        events = []
        if mount is not None:
            events.append((0.5, c_static, tf_msg(STORE2, 0.5, "base_link", "laser", *mount)))
        for k in range(30):
            t = 1.0 + 0.1 * k
            msg = odom_msg(STORE2, t, t, 0.0, 0.1 * t) if c_odom else tf_msg(STORE2, t, "odom", "base_link", t, 0.0, 0.1 * t)
            events.append((t, c_odom or c_tf, msg))
        for k in range(n_scans):
            t = first_scan + 0.25 * k
            events.append((t, c_scan, scan_msg(STORE2, t, [1.0 + k, np.nan, np.inf, 2.0, 3.0], angle_min)))
        for t, conn, msg in sorted(events, key=lambda e: e[0]):
            w.write(conn, int(t * 1e9), STORE2.serialize_cdr(msg, conn.msgtype))


def write_ros1(path: Path, compression: str | None = None):
    """A ROS1 bag with /scan and /odom only (odometry as write_ros2, 4 scans)."""
    w = Writer1(path)
    if compression:
        w.set_compression(getattr(Writer1.CompressionFormat, compression.upper()))
    with w:
        c_scan = w.add_connection("/scan", "sensor_msgs/msg/LaserScan", typestore=STORE1)
        c_odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=STORE1)
        events = [(1.0 + 0.1 * k, c_odom, odom_msg(STORE1, 1.0 + 0.1 * k, 1.0 + 0.1 * k, 0.0, 0.0)) for k in range(20)]
        events += [(1.05 + 0.25 * k, c_scan, scan_msg(STORE1, 1.05 + 0.25 * k, [1.0, 2.0, 3.0])) for k in range(4)]
        for t, conn, msg in sorted(events, key=lambda e: e[0]):
            w.write(conn, int(t * 1e9), STORE1.serialize_ros1(msg, conn.msgtype))
