"""Bag reading and pairing: the shipped ACES bag against aces_300.clf, and synthetic ROS1/ROS2
bags written with rosbags."""

import math

import numpy as np
import pytest

from bags import write_ros1, write_ros2
from conftest import ACES_300, ACES_BAG
from stormslam_gateway.bag import BagOptions, read_bag
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.geometry import normalize_angle
from stormslam_gateway.inputs import InputOptions, load_readings
from stormslam_gateway.pairing import pair


@pytest.fixture(scope="module")
def aces():
    return read_bag(ACES_BAG)


def test_aces_bag_reproduces_aces_300(aces):
    readings, skipped = pair(aces)
    assert (len(readings), skipped) == (7374, 0)
    assert aces.odometry_source == "/odom" and aces.mounting == (0.0, 0.0, 0.0)
    ref = read_carmen(ACES_300)
    theta_off = 0
    for a, b in zip(readings[:336], ref, strict=True):
        assert a.ranges.tobytes() == b.ranges.tobytes()
        assert a.stamp == pytest.approx(b.stamp, abs=1e-6)
        assert abs(a.odometry[0] - b.odometry[0]) < 0.003 and abs(a.odometry[1] - b.odometry[1]) < 0.003
        theta_off += abs(normalize_angle(a.odometry[2] - b.odometry[2])) > 1e-5
    # In 3 of the 336 readings the original logger took an odometry message up to 9 ms after the
    # scan; its heading differs there, the position by less than 3 mm.
    assert theta_off <= 3
    assert readings[0].angle_min == pytest.approx(-math.pi / 2) and readings[0].range_max == 50.0


def test_aces_interpolation_differs_from_latest(aces):
    latest, _ = pair(aces)
    interp, _ = pair(aces, "interpolate")
    gap = max(abs(a.odometry[0] - b.odometry[0]) for a, b in zip(latest, interp))
    assert 0.01 < gap < 0.5


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
@pytest.mark.parametrize("odometry", ["topic", "tf"])
def test_ros2_bag(tmp_path, storage, odometry):
    path = tmp_path / "bag"
    write_ros2(path, storage, odometry=odometry, first_scan=0.9)
    data = read_bag(path)
    assert data.odometry_source == ("/odom" if odometry == "topic" else "tf odom→base_link")
    assert data.mounting == pytest.approx((0.2, 0.0, 0.0))
    readings, skipped = pair(data)
    assert skipped == 1  # the scan at 0.9 s comes before the first odometry
    r = readings[0]  # scan at 1.15 s → latest odometry at 1.1 s
    assert r.stamp == pytest.approx(1.15) and r.odometry == pytest.approx((1.1, 0.0, 0.11))
    assert np.isnan(r.ranges[1]) and np.isinf(r.ranges[2]) and r.ranges[0] == 2.0
    ri = pair(data, "interpolate")[0][0]
    assert ri.odometry == pytest.approx((1.15, 0.0, 0.115))


def test_upside_down_laser_is_mirrored(tmp_path):
    path = tmp_path / "bag"
    write_ros2(path, "mcap", mount=(0.1, -0.05, 0.3, math.pi))
    r = pair(read_bag(path))[0][0]
    assert r.mounting == pytest.approx((0.1, -0.05, 0.3))
    assert (r.angle_min, r.angle_increment) == pytest.approx((math.pi / 2, -math.pi / 4))


def test_scan_not_centred_keeps_its_angles(tmp_path):
    path = tmp_path / "bag"
    write_ros2(path, "sqlite3", angle_min=-0.3)
    r = pair(read_bag(path))[0][0]
    assert (r.angle_min, r.angle_increment) == pytest.approx((-0.3, math.pi / 4))


def test_missing_mounting_warns_and_uses_zero(tmp_path):
    path = tmp_path / "bag"
    write_ros2(path, "sqlite3", mount=None)
    data = read_bag(path)
    assert data.mounting == (0.0, 0.0, 0.0) and "no tf base_link→laser" in data.warnings[0]


@pytest.mark.parametrize("compression", [None, "bz2", "lz4"])
def test_ros1_bag_compressed(tmp_path, compression):
    path = tmp_path / "x.bag"
    write_ros1(path, compression)
    readings = load_readings(path)
    assert len(readings) == 4 and readings[0].odometry == pytest.approx((1.0, 0.0, 0.0))


def test_topic_override_and_missing_topic(tmp_path):
    path = tmp_path / "bag"
    write_ros2(path, "sqlite3", scan_topic="/front/scan")
    assert len(read_bag(path).scans) == 5
    assert len(read_bag(path, BagOptions(scan_topic="/front/scan")).scans) == 5
    with pytest.raises(GatewayError, match="no LaserScan topic /scan"):
        read_bag(path, BagOptions(scan_topic="/scan"))
    with pytest.raises(GatewayError, match="no odometry topic /wheel"):
        read_bag(path, BagOptions(odom_topic="/wheel"))


def test_scans_without_odometry(tmp_path):
    path = tmp_path / "bag"
    write_ros2(path, "sqlite3", first_scan=0.1, n_scans=2)
    with pytest.raises(GatewayError, match="none of the 2 scans has odometry"):
        load_readings(path, InputOptions(BagOptions()))
    with pytest.raises(GatewayError, match="no odometry: no nav_msgs/Odometry topic and no tf"):
        read_bag(path, BagOptions(odom_topic="tf", odom_frame="world"))


def test_truncated_and_corrupt_bags(tmp_path):
    cut = tmp_path / "cut.bag"
    cut.write_bytes(ACES_BAG.read_bytes()[:200_000])
    with pytest.raises(GatewayError, match="truncated or corrupt bag"):
        read_bag(cut)
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"#ROSBAG V2.0\n" + bytes(1000))
    with pytest.raises(GatewayError, match="truncated or corrupt bag"):
        read_bag(junk)
