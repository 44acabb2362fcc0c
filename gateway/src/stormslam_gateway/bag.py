"""ROS1 bags (plain or compressed) and ROS2 bags (sqlite3, mcap) → scans, odometry, laser mounting.

Topics are auto-detected (the one sensor_msgs/LaserScan topic, preferring /scan; the one
nav_msgs/Odometry topic, preferring /odom; else tf odom→base_link) and can be overridden. The
laser mounting comes from tf (static first) as the chain base_link→…→<scan frame_id>; an
upside-down laser (its z axis pointing down) is expressed as a mirrored scan: angle_min and
angle_increment negated, mounting heading = heading of the laser's x axis. Stamps are header
stamps. Pairing scans with odometry is pairing.py's job.
"""

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from .errors import GatewayError
from .geometry import Pose, rotation_matrix, yaw_of

log = logging.getLogger(__name__)

LASER_SCAN = "sensor_msgs/msg/LaserScan"
ODOMETRY = "nav_msgs/msg/Odometry"
TF = "tf2_msgs/msg/TFMessage"


@dataclass
class BagOptions:
    scan_topic: str | None = None
    odom_topic: str | None = None  # a nav_msgs/Odometry topic; "tf" forces tf odom→base_link
    odom_frame: str = "odom"
    base_frame: str = "base_link"


@dataclass
class Scan:
    stamp: float
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: np.ndarray  # float32


@dataclass
class BagData:
    scans: list[Scan]
    odom_stamps: np.ndarray  # sorted, seconds
    odom_poses: np.ndarray  # (N, 3): x, y, theta in the odometry frame
    mounting: Pose
    odometry_source: str
    warnings: list[str] = field(default_factory=list)


def _stamp(header) -> float:
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def _pick(connections, msgtype: str, wanted: str | None, preferred: str, what: str, flag: str):
    topics = sorted({c.topic for c in connections if c.msgtype == msgtype})
    if wanted is not None:
        if wanted not in topics:
            raise GatewayError(f"no {what} topic {wanted} (the bag's {msgtype} topics: {', '.join(topics) or 'none'})")
        return wanted
    if len(topics) == 1:
        return topics[0]
    if preferred in topics:
        return preferred
    if topics:
        raise GatewayError(f"several {what} topics ({', '.join(topics)}): choose one with {flag}")
    return None


def read_bag(path: Path, options: BagOptions | None = None) -> BagData:
    """Reads a bag file (ROS1 .bag) or bag directory (ROS2); every problem is a GatewayError."""
    try:
        return _read(path, options or BagOptions())
    except GatewayError:
        raise
    except Exception as e:  # rosbags raises many types for corrupt, truncated or foreign files
        raise GatewayError(f"{path}: truncated or corrupt bag ({type(e).__name__}: {e})") from None


def _read(path: Path, opt: BagOptions) -> BagData:
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
        conns = reader.connections
        scan_topic = _pick(conns, LASER_SCAN, opt.scan_topic, "/scan", "LaserScan", "--scan-topic")
        if scan_topic is None:
            raise GatewayError(f"{path}: no sensor_msgs/LaserScan topic")
        odom_topic = None if opt.odom_topic == "tf" else _pick(conns, ODOMETRY, opt.odom_topic, "/odom", "odometry", "--odom-topic")
        tf_topics = {c.topic for c in conns if c.msgtype == TF}
        wanted = [c for c in conns if c.topic in {scan_topic, odom_topic} | tf_topics]

        scans, frames = [], set()
        odom: list[tuple[float, float, float, float]] = []
        static: dict[str, tuple[str, object]] = {}  # child → (parent, transform)
        dynamic: dict[str, tuple[str, object]] = {}
        for conn, _, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == scan_topic:
                scans.append(Scan(_stamp(msg.header), msg.angle_min, msg.angle_increment, msg.range_min,
                                  msg.range_max, np.asarray(msg.ranges, dtype=np.float32)))
                frames.add(msg.header.frame_id.lstrip("/"))
            elif conn.topic == odom_topic:
                p, q = msg.pose.pose.position, msg.pose.pose.orientation
                odom.append((_stamp(msg.header), p.x, p.y, yaw_of(q.x, q.y, q.z, q.w)))
            else:
                for t in msg.transforms:
                    parent, child = t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/")
                    if odom_topic is None and (parent, child) == (opt.odom_frame, opt.base_frame):
                        r, q = t.transform.translation, t.transform.rotation
                        odom.append((_stamp(t.header), r.x, r.y, yaw_of(q.x, q.y, q.z, q.w)))
                    elif conn.topic.endswith("tf_static"):
                        static[child] = (parent, t.transform)
                    else:
                        dynamic.setdefault(child, (parent, t.transform))
    if not scans:
        raise GatewayError(f"{path}: topic {scan_topic} has no messages")
    source = odom_topic or f"tf {opt.odom_frame}→{opt.base_frame}"
    if not odom:
        raise GatewayError(f"{path}: no odometry: no nav_msgs/Odometry topic and no tf {opt.odom_frame}→{opt.base_frame}")
    odom.sort()
    table = np.array(odom)
    warnings = []
    if len(frames) > 1:
        raise GatewayError(f"{path}: scans come from several frames ({', '.join(sorted(frames))})")
    laser_frame = frames.pop()
    mounting, flip, note = laser_mounting({**dynamic, **static}, opt.base_frame, laser_frame)
    if note:
        warnings.append(note)
    if flip:
        for s in scans:
            s.angle_min, s.angle_increment = -s.angle_min, -s.angle_increment
    for w in warnings:
        log.warning("%s: %s", path, w)
    return BagData(scans, table[:, 0], table[:, 1:], mounting, source, warnings)


def laser_mounting(tree: dict, base: str, laser: str) -> tuple[Pose, bool, str | None]:
    """(planar mounting, upside down?, warning) of the laser frame in the base frame, from a tf
    tree {child: (parent, geometry_msgs/Transform)}."""
    if laser == base:
        return (0.0, 0.0, 0.0), False, None
    chain, frame = [], laser
    while frame != base:
        if frame not in tree or len(chain) > 32:
            return (0.0, 0.0, 0.0), False, f"no tf {base}→{laser}: laser mounted at the robot's origin"
        parent, tf = tree[frame]
        chain.append(tf)
        frame = parent
    rot = np.eye(3)
    pos = np.zeros(3)
    for tf in reversed(chain):  # base → ... → laser
        r, q = tf.translation, tf.rotation
        pos = pos + rot @ np.array([r.x, r.y, r.z])
        rot = rot @ np.array(rotation_matrix(q.x, q.y, q.z, q.w))
    heading = math.atan2(rot[1, 0], rot[0, 0])
    flip = rot[2, 2] < 0
    note = None
    if abs(rot[2, 2]) < math.cos(math.radians(5)):
        note = f"laser frame {laser} is tilted {math.degrees(math.acos(min(1.0, abs(rot[2, 2])))):.1f}° from level"
    return (float(pos[0]), float(pos[1]), heading), bool(flip), note
