"""Properties of bag pairing (Hypothesis; tools/fuzz.sh runs them with many examples): every
scan at or after the first odometry becomes one reading, in order, with the latest (or the
interpolated) odometry; the others are counted; what comes out can be sent, and anything
unusable is a GatewayError — never another exception."""

import bisect
import math

import numpy as np
from hypothesis import example, given
from hypothesis import strategies as st

from stormslam_gateway import wire
from stormslam_gateway.bag import BagData, Scan
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.pairing import pair

stamps = st.floats(0, 2e9)  # header stamps: seconds and nanoseconds since the epoch
any_float = st.floats()  # a recorded pose or scan field may hold anything, NaN and inf too
finite = st.floats(-1e6, 1e6)


def scan(stamp, angle_min, angle_increment, range_min, range_max, count):
    return Scan(stamp, angle_min, angle_increment, range_min, range_max, np.arange(count, dtype=np.float32))


usable_scans = st.builds(scan, stamps, st.floats(-3.2, 3.2), st.floats(0.001, 0.1), st.floats(0, 1),
                         st.floats(2, 80), st.integers(1, 20))
any_scans = st.builds(scan, stamps, any_float, any_float, any_float, any_float, st.integers(0, 20))


def bag(scan_list, odometry):
    table = np.array(sorted(odometry))  # sorted by stamp, as bag.read_bag builds it
    return BagData(scan_list, table[:, 0], table[:, 1:], (0.0, 0.0, 0.0), "/odom")


def bags(scan_values, pose_values):
    odometry = st.lists(st.tuples(stamps, pose_values, pose_values, pose_values), min_size=1, max_size=20)
    return st.builds(bag, st.lists(scan_values, max_size=20), odometry)


@given(bags(usable_scans, finite), st.sampled_from(["latest", "interpolate"]))
def test_every_scan_after_the_first_odometry_is_paired_in_order(data, mode):
    first = data.odom_stamps[0]
    kept = [s for s in data.scans if s.stamp >= first]
    try:
        readings, skipped = pair(data, mode)
    except GatewayError:
        assert not kept  # refused only when no scan has odometry
        return
    assert skipped == len(data.scans) - len(kept)
    assert [r.stamp for r in readings] == [s.stamp for s in kept]
    for s, r in zip(kept, readings):
        i = bisect.bisect_right(data.odom_stamps.tolist(), s.stamp) - 1
        p = data.odom_poses[i]
        if mode == "latest":
            assert r.odometry == tuple(float(v) for v in p)
        elif i + 1 < len(data.odom_stamps) and data.odom_stamps[i + 1] > data.odom_stamps[i]:
            q = data.odom_poses[i + 1]
            for k in (0, 1):  # x and y lie between the two odometry poses around the scan
                lo, hi = sorted((p[k], q[k]))
                assert lo - 1e-9 * max(1.0, abs(lo)) <= r.odometry[k] <= hi + 1e-9 * max(1.0, abs(hi))
            assert -np.pi <= r.odometry[2] < np.pi
        else:  # after the last odometry (or at a repeated stamp): that odometry as it is
            assert r.odometry == tuple(float(v) for v in p)


@given(bags(any_scans, any_float), st.sampled_from(["latest", "interpolate"]))
# a NaN heading in the odometry crashed the interpolation (math.floor of NaN: a ValueError)
@example(bag([scan(1.0, 0.0, 0.01, 0.0, 10.0, 3)], [(0.0, 0.0, 0.0, 0.0), (2.0, 1.0, 0.0, math.nan)]),
         "interpolate")
def test_anything_paired_can_be_sent_and_anything_else_is_a_gateway_error(data, mode):
    try:
        readings, _ = pair(data, mode)
    except GatewayError:
        return
    for r in readings:
        wire.ScanFrame("s", 0, r)  # a WireFormatError here would crash the replay mid-way
