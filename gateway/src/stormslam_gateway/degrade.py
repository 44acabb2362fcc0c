"""Degraded odometry: a copy of a log whose odometry lies the way real robots' does, for the
robustness benchmarks (`./stormslam degrade`, README "Robustness to bad odometry").

The readings' odometry poses are taken apart into increments (each in the frame of the pose
before it), each increment is degraded, and the poses are composed again from the first one.
The laser data and the stamps stay as they are. Degradations, each off by default:

- turn slip: in an in-place turn (an increment that rotates more than `turn_rate` rad per metre
  it travels) only (1 − turn_slip) of the rotation is reported, as on carpet;
- scale error: every translation is reported (1 + scale_error) times as long;
- drift: the heading gains `drift` rad per second of log time;
- reverse sign loss: an increment that moves backwards is reported as moving forwards (the pose
  keeps advancing along the heading);
- dropouts: the odometry freezes for `dropout` seconds (the motion in that time is lost) at
  times drawn from `seed` with a mean gap of `dropout_every` seconds;
- time offset: the odometry given with a scan is the (degraded) odometry `time_offset` seconds
  after the scan's stamp (negative: before), interpolated between the readings' own odometry
  poses and held at the ends. Only the readings' odometry is known here, not the odometry
  stream the log was paired from, so the interpolation is between readings. Optionally on a
  clock bounded by the robot's speed (`offset_max_speed`, `offset_max_turn_rate`): an increment
  that moves faster than that by its stamps takes as long as the bound needs. For logs whose
  stamps are arrival times: Intel's scans come in bursts 1 ms apart after logging stalls, and
  "0.1 s later" by those stamps is up to ten readings and 0.8 m ahead, where 100 ms at that
  robot's speed is at most 0.1 m; on a clock of at most 1 m/s and 1 rad/s no reading is more
  than 0.1 m off (the clock runs 11% longer than the stamps).

Readings logged late are not motion. The Intel log has runs of up to a few readings whose scan
and odometry are from up to a second before the reading logged ahead of them (the odometry a
step back along the path, the next reading forward again); taken as increments they are
reversing that never happened, and sign loss turned each into a forward jump of twice the step
(105 of them over 0.2 m). So a run of at most MAX_LATE_RUN readings more than LATE_STEP behind
the reading before it, followed by one ahead of that reading again, is late: the increments
are degraded along the readings in path order, and a late reading keeps its clean offset from
the reading before it (its odometry still agrees with its scan; with a time offset too, the
offset being taken along the readings in path order). ACES has none; Intel 263 runs, 518
readings.
"""

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .errors import GatewayError
from .geometry import Pose, normalize_angle, ominus, oplus
from .reading import LaserReading

KINDS = ("turns", "reversing", "frozen")
LATE_STEP = 0.01  # m behind the reading before: smaller steps back are encoder jitter
MAX_LATE_RUN = 10


@dataclass(frozen=True)
class DegradeOptions:
    turn_slip: float = 0.0
    turn_rate: float = 3.0
    scale_error: float = 0.0
    drift: float = 0.0  # rad/s
    reverse_sign_loss: bool = False
    dropout: float = 0.0
    dropout_every: float = 60.0
    time_offset: float = 0.0
    offset_max_speed: float = math.inf  # m/s
    offset_max_turn_rate: float = math.inf  # rad/s
    seed: int = 1

    def describe(self) -> str:
        """The options that differ from the defaults, as name=value (drift in rad/s)."""
        default = DegradeOptions()
        changed = [f"{f.name}={getattr(self, f.name)}" for f in fields(self)
                   if getattr(self, f.name) != getattr(default, f.name)]
        return " ".join(changed) or "no degradation"

    def check(self) -> "DegradeOptions":
        if not 0 <= self.turn_slip <= 1:
            raise GatewayError(f"--turn-slip must be in [0, 1]: {self.turn_slip}")
        if not self.turn_rate > 0:
            raise GatewayError(f"--turn-rate must be positive: {self.turn_rate}")
        if not -1 < self.scale_error < 10:
            raise GatewayError(f"--scale-error must be in (-1, 10): {self.scale_error}")
        if not (self.dropout >= 0 and self.dropout_every > 0):
            raise GatewayError(f"--dropout must be ≥ 0 and --dropout-every positive: "
                               f"{self.dropout}, {self.dropout_every}")
        for name in ("drift", "time_offset"):
            if not math.isfinite(getattr(self, name)):
                raise GatewayError(f"--{name.replace('_', '-')} must be finite")
        for name in ("offset_max_speed", "offset_max_turn_rate"):
            if not getattr(self, name) > 0:
                raise GatewayError(f"--{name.replace('_', '-')} must be positive: {getattr(self, name)}")
        return self


@dataclass
class DegradeReport:
    """How many increments each degradation changed (of `increments`)."""

    increments: int = 0
    counts: dict[str, int] = field(default_factory=lambda: dict.fromkeys(KINDS, 0))
    late: int = 0

    def summary(self) -> str:
        return (", ".join(f"{k} {v}" for k, v in self.counts.items()) + f" of {self.increments} increments"
                + f" ({self.late} readings logged late kept at their place on the path)")


def _behind(pose: Pose, base: Pose) -> float:
    """How far pose lies behind base along base's heading (negative: ahead)."""
    return -ominus(pose, base)[0]


def late_readings(readings: list[LaserReading]) -> set[int]:
    """Indices of the readings logged late (see the module's notes)."""
    late: set[int] = set()
    k = 1
    while k < len(readings) - 1:
        base = readings[k - 1].odometry
        if _behind(readings[k].odometry, base) > LATE_STEP:
            end = k + 1  # the first reading after the run
            while end < len(readings) and end - k < MAX_LATE_RUN and _behind(readings[end].odometry, base) > 0:
                end += 1
            if end < len(readings) and _behind(readings[end].odometry, base) < 0:
                late.update(range(k, end))
                k = end + 1
                continue
        k += 1
    return late


def dropout_windows(start: float, end: float, options: DegradeOptions) -> list[tuple[float, float]]:
    """The [from, to) intervals of log time in which the odometry is frozen: gaps between them
    drawn exponentially with mean dropout_every, from a generator seeded with options.seed."""
    if options.dropout <= 0:
        return []
    rng = np.random.default_rng(options.seed)
    windows, t = [], start
    while True:
        t += rng.exponential(options.dropout_every)
        if t >= end:
            return windows
        windows.append((t, t + options.dropout))
        t += options.dropout


def _frozen(t: float, windows: list[tuple[float, float]]) -> bool:
    return any(a <= t < b for a, b in windows)


def degrade_increment(d: Pose, seconds: float, options: DegradeOptions, report: DegradeReport) -> Pose:
    """One odometry increment (in the frame of the pose before it) as the degraded odometry
    reports it; `seconds` is the log time it spans."""
    dx, dy, dt = d
    travel = math.hypot(dx, dy)
    if options.turn_slip and abs(dt) > options.turn_rate * travel:
        dt *= 1 - options.turn_slip
        report.counts["turns"] += 1
    if options.reverse_sign_loss and dx < 0:
        dx = -dx
        report.counts["reversing"] += 1
    scale = 1 + options.scale_error
    return dx * scale, dy * scale, dt + options.drift * seconds


def _interpolate(stamps: np.ndarray, poses: list[Pose], t: float) -> Pose:
    """The pose at time t between the two readings around it (held before the first and after
    the last); the heading is interpolated along the shorter way round."""
    k = int(np.searchsorted(stamps, t, side="right"))
    if k == 0:
        return poses[0]
    if k == len(poses):
        return poses[-1]
    t0, t1 = stamps[k - 1], stamps[k]
    f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
    a, b = poses[k - 1], poses[k]
    dt = normalize_angle(b[2] - a[2])
    return a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), normalize_angle(a[2] + f * dt)


def offset_clock(stamps: list[float], poses: list[Pose], options: DegradeOptions) -> np.ndarray:
    """The times at which the time offset takes the poses: the stamps, but that an increment
    moving faster than options.offset_max_speed or offset_max_turn_rate by them takes as long
    as that bound needs (the clock then runs later than the stamps from there on; where no
    increment is that fast it is the stamps exactly)."""
    clock, late = [stamps[0]], 0.0  # late: how far the clock runs behind the stamps
    for k in range(1, len(poses)):
        (x0, y0, t0), (x1, y1, t1) = poses[k - 1], poses[k]
        needs = max(math.hypot(x1 - x0, y1 - y0) / options.offset_max_speed,
                    abs(normalize_angle(t1 - t0)) / options.offset_max_turn_rate)
        late += max(0.0, needs - (stamps[k] - stamps[k - 1]))
        clock.append(stamps[k] + late)
    return np.array(clock)


def _offset(readings: list[LaserReading], poses: list[Pose], late: set[int],
            options: DegradeOptions) -> list[Pose]:
    """The poses options.time_offset later, along the readings in path order; a late reading
    keeps its offset from the reading before it."""
    order = [k for k in range(len(readings)) if k not in late]
    track = [poses[k] for k in order]
    clock = offset_clock([readings[k].stamp for k in order], track, options)
    at = dict(zip(order, clock))
    out: list[Pose] = []
    prev = 0
    for k in range(len(readings)):
        if k in late:
            out.append(oplus(out[prev], ominus(poses[k], poses[prev])))
        else:
            out.append(_interpolate(clock, track, at[k] + options.time_offset))
            prev = k
    return out


def degrade(readings: list[LaserReading], options: DegradeOptions) -> tuple[list[LaserReading], DegradeReport]:
    """The readings with degraded odometry, and what was changed."""
    options.check()
    report = DegradeReport(increments=max(len(readings) - 1, 0))
    if not readings:
        return [], report
    windows = dropout_windows(readings[0].stamp, readings[-1].stamp, options)
    late = late_readings(readings)
    report.late = len(late)
    poses = [readings[0].odometry]
    prev = 0  # the last reading in path order, and its degraded pose
    for k, cur in enumerate(readings[1:], start=1):
        if _frozen(cur.stamp, windows):
            report.counts["frozen"] += 1
            poses.append(poses[prev])
        elif k in late:
            poses.append(oplus(poses[prev], ominus(cur.odometry, readings[prev].odometry)))
        else:
            d = ominus(cur.odometry, readings[prev].odometry)
            poses.append(oplus(poses[prev], degrade_increment(d, cur.stamp - readings[prev].stamp, options, report)))
        if k not in late:
            prev = k
    if options.time_offset:
        poses = _offset(readings, poses, late, options)
    return [replace(r, odometry=p) for r, p in zip(readings, poses)], report
