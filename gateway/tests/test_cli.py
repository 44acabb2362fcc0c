"""The command line: convert, and bad input giving one clear line on stderr and exit status 2."""

import re
import subprocess
import sys

import pytest

from conftest import ACES_300, ACES_BAG
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.wire import read_scan_file


def run(*args, timeout=60):
    return subprocess.run([sys.executable, "-m", "stormslam_gateway", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def assert_clear_error(proc, text):
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert lines[-1].startswith("stormslam: error: ") and text in lines[-1], proc.stderr
    assert "Traceback" not in proc.stderr and "warning" not in proc.stderr and len(lines) <= 2, proc.stderr


def test_convert_bag_to_carmen_and_wire(tmp_path):
    clf, bin_ = tmp_path / "aces.clf", tmp_path / "aces.bin"
    assert run("convert", ACES_BAG, clf).returncode == 0
    assert run("convert", ACES_BAG, bin_, "--session", "aces").returncode == 0
    from_log, frames = read_carmen(clf), read_scan_file(bin_)
    assert len(from_log) == len(frames) == 7374
    assert [f.sequence for f in frames[:3]] == [0, 1, 2] and frames[0].session == "aces"
    for a, f in zip(from_log[:500], frames):
        b = f.reading
        assert a.ranges.tobytes() == b.ranges.tobytes() and a.stamp == b.stamp and a.odometry == b.odometry
        assert a.angle_min == pytest.approx(b.angle_min) and a.angle_increment == pytest.approx(b.angle_increment)


def test_convert_carmen_to_wire_keeps_every_bit(tmp_path):
    out = tmp_path / "aces300.bin"
    assert run("convert", ACES_300, out).returncode == 0
    assert all(a.same_as(f.reading) for a, f in zip(read_carmen(ACES_300), read_scan_file(out), strict=True))


def test_missing_input(tmp_path):
    assert_clear_error(run("convert", tmp_path / "nope.bag", tmp_path / "x.clf"), "no such file")


def test_unknown_input_type(tmp_path):
    (tmp_path / "x.jpg").write_bytes(b"")
    assert_clear_error(run("convert", tmp_path / "x.jpg", tmp_path / "x.clf"),
                       "x.jpg: empty file: not a bag, CARMEN log, Simbad CSV or wire file")


def test_truncated_bag(tmp_path):
    cut = tmp_path / "cut.bag"
    cut.write_bytes(ACES_BAG.read_bytes()[:100_000])
    assert_clear_error(run("convert", cut, tmp_path / "x.clf"), "cut.bag: truncated or corrupt bag")


def test_malformed_log(tmp_path):
    bad = tmp_path / "bad.clf"
    bad.write_text("FLASER 3 1 2\n")
    assert_clear_error(run("convert", bad, tmp_path / "x.bin"), "bad.clf:1: FLASER with 3 beams needs 14 fields")


def test_corrupt_wire_file(tmp_path):
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"SSLM\x01\x00\x01\x00\xff\x00\x00\x00")
    assert_clear_error(run("info", bad), "truncated")


def test_replay_without_broker(tmp_path, monkeypatch):
    monkeypatch.delenv("STORMSLAM_BROKER_URL", raising=False)
    assert_clear_error(run("replay", ACES_300), "no broker")


def test_replay_unreachable_broker(tmp_path):
    proc = run("replay", ACES_300, "--broker", "amqp://user:secret@127.0.0.1:1/%2F", "--timeout", "2", "--out",
               tmp_path, timeout=30)
    # a broker away at the start may be restarting: one warning, tried again for --timeout, one error
    *_, warning, error = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert warning.startswith("stormslam: warning: cannot reach the broker at amqp://127.0.0.1:1/")
    assert error.startswith("stormslam: error: cannot reach the broker at amqp://127.0.0.1:1/")
    assert error.endswith("not reachable within --timeout 2 s")
    assert "secret" not in proc.stderr


def test_session_ids_are_unique_safe_and_not_to_be_guessed(tmp_path):
    from stormslam_gateway.session import check_session, new_session
    ids = {new_session(tmp_path / "my bag.v2.bag") for _ in range(3)}
    assert len(ids) == 3 and all(check_session(s) and s.startswith("my_bag_v2-") for s in ids)
    # 64 random bits after the readable part, also for the longest stem
    longest = new_session(tmp_path / ("x" * 100 + ".bag"))
    assert check_session(longest) and re.fullmatch(r"x{28}-\d{8}T\d{6}-[0-9a-f]{16}", longest)


def test_replay_unreachable_zookeeper(broker_url, tmp_path):
    proc = run("replay", ACES_300, "--broker", broker_url, "--zk", "127.0.0.1:1", "--out", tmp_path, timeout=30)
    assert_clear_error(proc, "cannot reach ZooKeeper at 127.0.0.1:1")


def test_replay_checks_its_output_folder_before_anything_else(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    # an unreachable broker: the folder is refused first, so no replay is lost to it
    broker = "amqp://user:secret@127.0.0.1:1/%2F"
    assert_clear_error(run("replay", ACES_300, "--broker", broker, "--out", blocker),
                       f"{blocker}: exists and is not a directory")
    assert_clear_error(run("replay", ACES_300, "--broker", broker, "--out", blocker / "out"),
                       f"{blocker / 'out'}: cannot write there (not a directory)")


def test_convert_checks_its_output_before_reading(tmp_path):
    assert_clear_error(run("convert", ACES_300, tmp_path), f"{tmp_path}: is a directory")
    assert_clear_error(run("convert", ACES_300, tmp_path / "no" / "x.bin"), "no folder")


def test_bag_without_a_laser_scan_topic(tmp_path):
    from rosbags.rosbag1 import Writer
    from bags import STORE1, odom_msg
    bag = tmp_path / "odometry-only.bag"
    with Writer(bag) as w:
        odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=STORE1)
        for i in range(3):
            w.write(odom, (1 + i) * 10**9, STORE1.serialize_ros1(odom_msg(STORE1, 1.0 + i, 0.1 * i, 0, 0),
                                                                  "nav_msgs/msg/Odometry"))
    assert_clear_error(run("convert", bag, tmp_path / "x.bin"), "odometry-only.bag: no sensor_msgs/LaserScan topic")
