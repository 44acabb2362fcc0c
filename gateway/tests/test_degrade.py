"""`degrade`: each degradation does what it says on a hand-made trajectory, changes nothing
else, and the command writes a log the readers take back."""

import math

import numpy as np
import pytest

from conftest import ACES_300, REPO
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.degrade import DegradeOptions, degrade, dropout_windows, late_readings
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.geometry import ominus
from stormslam_gateway.reading import LaserReading
from test_cli import assert_clear_error, run

FIXTURE = REPO / "testdata" / "degraded" / "aces_300_slip50.clf"


def reading(stamp, pose):
    return LaserReading(stamp, pose, (0.0, 0.0, 0.0), -math.pi / 2, math.pi / 4, 0.0, 50.0,
                        np.full(5, 3.0, dtype=np.float32))


def track(*increments, start=(1.0, 2.0, 0.5), dt=0.1):
    """Readings dt apart whose odometry moves by the given robot-frame increments."""
    poses = [start]
    for dx, dy, dth in increments:
        x, y, t = poses[-1]
        c, s = math.cos(t), math.sin(t)
        poses.append((x + c * dx - s * dy, y + s * dx + c * dy, t + dth))
    return [reading(10 + k * dt, p) for k, p in enumerate(poses)]


def increments(readings):
    return [ominus(b.odometry, a.odometry) for a, b in zip(readings, readings[1:])]


DRIVE = (0.1, 0.0, 0.0)
TURN = (0.0, 0.0, 0.2)  # in place: rotation, no travel
CURVE = (0.1, 0.0, 0.1)  # 1 rad per metre: driving, not an in-place turn
BACK = (-0.1, 0.0, 0.0)


def test_no_option_changes_nothing():
    r = track(DRIVE, TURN, CURVE, BACK)
    out, report = degrade(r, DegradeOptions())
    assert all(o.odometry == pytest.approx(a.odometry) for o, a in zip(out, r, strict=True))
    assert report.counts == {"turns": 0, "reversing": 0, "frozen": 0}


def test_turn_slip_leaves_out_part_of_in_place_turns_only():
    r = track(DRIVE, TURN, CURVE, TURN)
    out, report = degrade(r, DegradeOptions(turn_slip=0.5))
    got = increments(out)
    assert got[1] == pytest.approx((0, 0, 0.1)) and got[3] == pytest.approx((0, 0, 0.1))
    assert got[0] == pytest.approx(DRIVE) and got[2] == pytest.approx(CURVE)
    assert report.counts["turns"] == 2
    # the turn-rate threshold decides what an in-place turn is
    out, _ = degrade(r, DegradeOptions(turn_slip=0.5, turn_rate=0.5))
    assert increments(out)[2] == pytest.approx((0.1, 0, 0.05))


def test_scale_error_lengthens_translation_and_keeps_rotation():
    out, _ = degrade(track(DRIVE, CURVE, TURN), DegradeOptions(scale_error=0.05))
    assert increments(out) == [pytest.approx((0.105, 0, 0)), pytest.approx((0.105, 0, 0.1)),
                               pytest.approx(TURN)]


def test_drift_turns_the_heading_at_a_constant_rate():
    r = track(*[DRIVE] * 600)  # 60 s
    out, _ = degrade(r, DegradeOptions(drift=math.radians(2) / 60))
    turned = out[-1].odometry[2] - out[0].odometry[2]
    assert turned == pytest.approx(math.radians(2))


def test_reverse_sign_loss_moves_forwards_instead():
    out, report = degrade(track(DRIVE, BACK, BACK), DegradeOptions(reverse_sign_loss=True))
    assert increments(out) == [pytest.approx(DRIVE)] * 3
    assert report.counts["reversing"] == 2
    assert out[-1].odometry[0] - out[0].odometry[0] == pytest.approx(0.3 * math.cos(0.5))


def test_a_reading_logged_late_is_not_reversing():
    # the third reading is the one from between the first two, logged after the second
    r = track(DRIVE, DRIVE, DRIVE)
    late = reading(r[2].stamp + 0.01, r[1].odometry)
    logged = [r[0], r[2], late, r[3]]
    assert late_readings(logged) == {2}
    out, report = degrade(logged, DegradeOptions(reverse_sign_loss=True, scale_error=0.5))
    assert report.counts["reversing"] == 0 and report.late == 1
    # the path goes on from the second reading as if the late one were not there, and the late
    # one keeps its place on it, a step behind
    assert increments([out[0], out[1], out[3]]) == [pytest.approx((0.3, 0, 0)), pytest.approx((0.15, 0, 0))]
    assert ominus(out[2].odometry, out[1].odometry) == pytest.approx((-0.1, 0, 0))
    # a step back the next reading does not undo is reversing, and a millimetre back is jitter
    assert late_readings(track(DRIVE, BACK, BACK, DRIVE)) == set()
    assert late_readings(track(DRIVE, (-0.005, 0, 0), DRIVE)) == set()


def test_dropouts_freeze_the_odometry_and_lose_the_motion():
    r = track(*[DRIVE] * 3000)  # 300 s
    o = DegradeOptions(dropout=2.0, dropout_every=30.0, seed=7)
    windows = dropout_windows(r[0].stamp, r[-1].stamp, o)
    assert windows == dropout_windows(r[0].stamp, r[-1].stamp, o)  # seeded
    assert windows != dropout_windows(r[0].stamp, r[-1].stamp, DegradeOptions(dropout=2.0, dropout_every=30.0, seed=8))
    assert 4 <= len(windows) <= 20 and all(b - a == pytest.approx(2.0) for a, b in windows)
    out, report = degrade(r, o)
    frozen = [k for k, a in enumerate(r[1:], start=1) if any(w0 <= a.stamp < w1 for w0, w1 in windows)]
    assert report.counts["frozen"] == len(frozen) > 0
    assert all(out[k].odometry == out[k - 1].odometry for k in frozen)
    travelled = sum(math.hypot(d[0], d[1]) for d in increments(out))
    assert travelled == pytest.approx(0.1 * (3000 - len(frozen)))


def test_time_offset_gives_each_scan_the_odometry_of_later():
    r = track(*[DRIVE] * 10, dt=0.1)
    out, _ = degrade(r, DegradeOptions(time_offset=0.05))
    # half a reading ahead: half an increment further, and held after the last reading
    assert ominus(out[3].odometry, r[3].odometry) == pytest.approx((0.05, 0, 0))
    assert out[-1].odometry == pytest.approx(r[-1].odometry)
    out, _ = degrade(r, DegradeOptions(time_offset=-0.1))
    assert out[4].odometry == pytest.approx(r[3].odometry) and out[0].odometry == r[0].odometry


def test_time_offset_on_a_clock_bounded_by_the_robots_speed_takes_a_burst_at_its_pace():
    # after a stall, ten readings 1 ms apart, 0.1 m each (100 m/s by their stamps, as the
    # Intel log's arrival stamps have it): by the stamps, 50 ms later is past the burst's end
    burst = track(*[DRIVE] * 10, dt=0.001)
    out, _ = degrade(burst, DegradeOptions(time_offset=0.05))
    assert out[2].odometry == pytest.approx(burst[-1].odometry)
    # at 1 m/s the burst takes a second, and 50 ms later is half a step
    out, _ = degrade(burst, DegradeOptions(time_offset=0.05, offset_max_speed=1.0))
    assert ominus(out[2].odometry, burst[2].odometry) == pytest.approx((0.05, 0, 0))
    # turns too: 0.2 rad in 1 ms, at 1 rad/s
    spin = track(*[TURN] * 10, dt=0.001)
    out, _ = degrade(spin, DegradeOptions(time_offset=0.05, offset_max_turn_rate=1.0))
    assert ominus(out[2].odometry, spin[2].odometry) == pytest.approx((0, 0, 0.05))
    # where the robot is slower than the bound, the clock is the stamps
    drive = track(*[DRIVE] * 10, dt=0.2)  # 0.5 m/s
    plain, _ = degrade(drive, DegradeOptions(time_offset=0.05))
    bounded, _ = degrade(drive, DegradeOptions(time_offset=0.05, offset_max_speed=1.0))
    assert [r.odometry for r in bounded] == [r.odometry for r in plain]


def test_time_offset_keeps_a_reading_logged_late_at_its_place():
    # the late reading is no vertex of the track the offset interpolates on: the others get the
    # pose half a step on along the path, the late one stays a step behind the one before it
    r = track(*[DRIVE] * 4)
    late = reading(r[2].stamp + 0.01, r[1].odometry)
    logged = [r[0], r[1], r[2], late, r[3], r[4]]
    out, _ = degrade(logged, DegradeOptions(time_offset=0.05))
    for k in (0, 1, 2, 4):
        assert ominus(out[k].odometry, logged[k].odometry) == pytest.approx((0.05, 0, 0)), k
    assert ominus(out[3].odometry, out[2].odometry) == pytest.approx((-0.1, 0, 0))


def test_time_offset_interpolates_the_heading_the_short_way_round():
    r = track((0, 0, 0.2), start=(0, 0, math.pi - 0.1))
    out, _ = degrade(r, DegradeOptions(time_offset=0.05))
    assert abs(out[0].odometry[2]) == pytest.approx(math.pi, abs=1e-9)


def test_laser_data_and_stamps_are_kept():
    r = read_carmen(ACES_300)
    out, _ = degrade(r, DegradeOptions(turn_slip=0.5, scale_error=0.05, drift=0.001, time_offset=0.1))
    assert all(a.ranges.tobytes() == b.ranges.tobytes() and a.stamp == b.stamp for a, b in zip(r, out, strict=True))


@pytest.mark.parametrize("options, text", [
    (DegradeOptions(turn_slip=1.5), "--turn-slip"),
    (DegradeOptions(scale_error=-1), "--scale-error"),
    (DegradeOptions(dropout=1, dropout_every=0), "--dropout"),
    (DegradeOptions(time_offset=math.nan), "--time-offset"),
    (DegradeOptions(time_offset=0.1, offset_max_speed=0), "--offset-max-speed"),
    (DegradeOptions(offset_max_turn_rate=-1), "--offset-max-turn-rate"),
])
def test_bad_options_are_refused(options, text):
    with pytest.raises(GatewayError, match=text):
        degrade(track(DRIVE), options)


@pytest.mark.parametrize("name, options, described, changed", [
    ("aces_300_slip50.clf", ["--turn-slip", "0.5"], "turn_slip=0.5", "turns 84,"),
    ("aces_300_offset100.clf", ["--time-offset", "0.1"], "time_offset=0.1", "frozen 0 "),
    ("aces_300_dropout2.clf", ["--dropout", "2", "--dropout-every", "20"],
     "dropout=2.0 dropout_every=20.0", "frozen 24 "),
])
def test_command_writes_the_shipped_fixtures(tmp_path, name, options, described, changed):
    """The fixtures in testdata/degraded/ are this command's output."""
    out = tmp_path / name
    proc = run("degrade", ACES_300, out, *options)
    assert proc.returncode == 0, proc.stderr
    assert changed in proc.stderr
    assert out.read_text().startswith(f"# written by stormslam degrade from aces_300.clf: {described}\n")
    assert out.read_bytes() == (FIXTURE.parent / name).read_bytes()
    assert len(read_carmen(out)) == len(read_carmen(ACES_300))


def test_command_refuses_a_bad_option_in_one_line(tmp_path):
    assert_clear_error(run("degrade", ACES_300, tmp_path / "x.clf", "--turn-slip", "2"), "--turn-slip")
