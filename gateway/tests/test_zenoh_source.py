"""Live input over Zenoh (zenoh_source.py) from a real Zenoh peer on loopback that publishes the
shipped ACES bag as zenoh-bridge-ros2dds would (tests/ros2_robot.py): the readings equal the
bag's, and `live` maps them through a cloud and publishes the map back."""

import threading
import time

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from ros2_robot import BAG, Robot, bag_messages, free_endpoint
from stormslam_gateway.cli import main
from stormslam_gateway.inputs import load_readings
from stormslam_gateway.zenoh_source import LiveOptions, ZenohSource

SCANS = 40
ROS2 = get_typestore(Stores.ROS2_HUMBLE)


@pytest.fixture(scope="module")
def messages():
    return bag_messages(SCANS)


@pytest.fixture
def robot():
    r = Robot(free_endpoint())
    yield r
    r.close()


def test_readings_from_zenoh_equal_the_bags(robot, messages):
    source = ZenohSource(LiveOptions(endpoint=robot.endpoint, idle=3.0))
    try:
        for topic in ("/scan", "/odom", "/tf_static"):
            robot.wait_for_subscriber(topic)
        threading.Thread(target=robot.play, args=(messages,), daemon=True).start()
        got = [r for r in source.readings() if r is not None]
    finally:
        source.close()
    expected = load_readings(BAG)[:SCANS]
    assert len(got) == SCANS
    assert all(a.same_as(b) for a, b in zip(got, expected)), "a reading differs from the bag's"
    assert source.undecodable == source.without_odometry == 0


def test_a_sample_that_is_not_cdr_is_counted_not_fatal(robot, messages):
    source = ZenohSource(LiveOptions(endpoint=robot.endpoint, idle=2.0))
    try:
        robot.wait_for_subscriber("/scan")
        robot.wait_for_subscriber("/odom")
        robot.play([("/scan", "", b"\x00\x01garbage")] + messages[:20])
        got = [r for r in source.readings() if r is not None]
    finally:
        source.close()
    assert source.undecodable == 1 and len(got) >= 1


def test_live_maps_what_arrives_and_publishes_the_map_back(robot, messages, broker_url, cloud_factory,
                                                           tmp_path):
    session = f"t-live-{time.time_ns()}"
    cloud_factory(session=session, map_every=10)
    robot.listen("/map")
    robot.listen("/tf")

    def play_when_heard():
        for topic in ("/scan", "/odom", "/tf_static"):
            robot.wait_for_subscriber(topic, 30)
        robot.play(messages, pause=0.01)

    threading.Thread(target=play_when_heard, daemon=True).start()
    code = main(["live", "--zenoh", robot.endpoint, "--broker", broker_url, "--session", session,
                 "--idle", "3", "--linger", "2", "--timeout", "5", "--publish", "--no-progress",
                 "--out", str(tmp_path)])
    assert code == 0
    tum = (tmp_path / "trajectory.tum").read_text().splitlines()
    assert 1 <= len(tum) <= SCANS and (tmp_path / "map.pgm").exists()
    heard: dict[str, list[bytes]] = {}
    while not robot.heard.empty():
        key, payload = robot.heard.get()
        heard.setdefault(key, []).append(payload)
    grid = ROS2.deserialize_cdr(heard["map"][-1], "nav_msgs/msg/OccupancyGrid")
    assert (grid.info.width, grid.info.height) == (4, 3) and grid.header.frame_id == "map"
    tf = ROS2.deserialize_cdr(heard["tf"][-1], "tf2_msgs/msg/TFMessage").transforms[0]
    assert (tf.header.frame_id, tf.child_frame_id) == ("map", "odom")
    assert np.isfinite(tf.transform.translation.x)
