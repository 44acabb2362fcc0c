"""Replay: stream readings to the cloud and collect its replies (docs/gateway-protocol.md).

Rates: "lossless" keeps at most `window` scans unanswered (a pose reply for sequence s answers
every scan up to s) and fails with a clear error when no reply comes for `timeout` seconds;
"realtime" sends at the recording's pace (or `speed` times it) and the cloud drops what it cannot keep up with;
"max" sends as fast as the broker confirms; both send the second scan only once the first is
answered. A scan refusal ends its scan as a pose reply would, but releases only its own
sequence: the scan is never sent again, has no pose in the outputs, and the run ends as partial. Replies that do not decode, belong to another session or answer nothing
outstanding are ignored and counted. Map replies are assembled
(maps.MapAssembler) and acknowledged, so the cloud sends the next map as its changes. After the last pose the replay
lingers until a map reply and a settled trajectory reply at least as new as that pose have arrived.

Faults: a broker away at the start, or a broken broker connection (a broker restart), is
(re)connected with bounded backoff for up to `timeout` seconds, the queues declared again, and in lossless mode the unanswered scans are sent
again — as they are after `resend_after` seconds without a reply (a scan lost on the way); the
cloud discards a scan it has taken already.
"""

import itertools
import logging
import time
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path

from tqdm import tqdm

from . import wire
from .broker import Broker, BrokerLost, BrokerUnreachable, redact
from .errors import GatewayError
from . import journal
from .geometry import Pose, ominus, oplus
from .journal import Journal
from .maps import MapAssembler
from .outputs import write_map, write_timings, write_tum
from .reading import LaserReading
from .rosout import write_ros_bag
from .registry import Registration, record
from .zk_digest import Digest
from .session import ack_queue, reply_queue, scan_queue

log = logging.getLogger(__name__)
RATES = ("lossless", "realtime", "max")
RECONNECT_DELAYS = (0.25, 0.5, 1.0, 2.0)  # seconds between reconnection attempts, the last repeated


@dataclass
class ReplayOptions:
    broker_url: str
    session: str
    zk: str | None = None
    zk_digest: Digest | None = None  # the registry's credentials (zk_digest.from_environment)
    rate: str = "lossless"
    speed: float = 1.0  # realtime: times as fast as recorded
    window: int = 2
    timeout: float = 30.0  # longest wait for a reply (or for the broker to come back) before giving up
    resend_after: float = 5.0  # lossless: seconds without a reply before the unanswered scans go again
    connect_timeout: float = 5.0
    linger: float = 30.0  # after the last pose, longest wait for the final map and settled trajectory
    progress: bool = True
    whole_maps: bool = False  # acknowledge no maps: the cloud then sends every map whole
    watchers: tuple = ()  # live outputs (live.LiveFeed, foxglove_feed.FoxgloveFeed): told of every reply
    journal: Path | None = None  # folder of the answers journal (journal.py), if one is kept
    resume: bool = False  # go on with the session from the journal's answers (journal.load)


@dataclass
class ReplayResult:
    sent: int = 0
    poses: dict[int, Pose] = field(default_factory=dict)
    covariances: dict[int, tuple[float, ...]] = field(default_factory=dict)
    timings: list[dict] = field(default_factory=list)
    map: wire.MapReply | None = None  # the newest map assembled
    map_bytes: dict[int, int] = field(default_factory=dict)  # reading -> map reply bytes that came with it
    map_gaps: int = 0  # changes whose base map was not held (a whole map was asked for)
    map_bytes_log: list[int] = field(default_factory=list)  # frame size of every map reply, in order
    trajectory: wire.TrajectoryReply | None = None  # the smoothed path of the highest step
    last_step: int = -1  # highest filter step among the accepted pose replies
    refusals: dict[int, wire.ScanRefusal] = field(default_factory=dict)  # sequence -> its refusal, as they came
    malformed: int = 0
    ignored: int = 0
    reconnects: int = 0  # broker connections lost and made again
    resent: int = 0  # scans sent again (after a reconnect, or --resend-after without a reply)
    reregistered: int = 0  # ZooKeeper registrations made again after an expired session
    elapsed: float = 0.0
    partial: str | None = None  # why the run ended before every scan was answered, if it did

    @property
    def answered(self) -> int:
        return len(self.poses)

    @property
    def map_replies(self) -> tuple[int, int]:
        """(map replies received, their bytes)."""
        return len(self.map_bytes_log), sum(self.map_bytes_log)

    @property
    def last_answered(self) -> int:
        return max(self.poses, default=-1)

    def dropped(self, final: bool = False) -> int:
        """Sent readings without a pose or a refusal: those before the latest answer (or all, at
        the end)."""
        horizon = self.sent if final else self.last_answered + 1
        return (horizon - sum(1 for s in self.poses if s < horizon)
                - sum(1 for s in self.refusals if s < horizon))

    @property
    def refused(self) -> dict[str, dict]:
        """Per reason, in the order of their first refusals: {"count", "first" (its sequence),
        "detail" (its detail)} — run.json's "refused"."""
        out: dict[str, dict] = {}
        for r in self.refusals.values():
            entry = out.setdefault(r.reason.value, {"count": 0, "first": r.sequence, "detail": r.detail})
            entry["count"] += 1
        return out

    def refusal_reason(self) -> str | None:
        """Why a run with refused scans is partial, in one line: `N scans refused by the cloud
        (REASON: first detail)`; several reasons each with its count."""
        refused = self.refused
        if not refused:
            return None
        if len(refused) == 1:
            (reason, e), = refused.items()
            why = f"{reason}: {e['detail']}"
        else:
            why = "; ".join(f"{reason}, {e['count']} scans: {e['detail']}" for reason, e in refused.items())
        return f"{len(self.refusals)} scans refused by the cloud ({why})"


class _Session:
    """The replay loop's state: what was sent when, and what came back."""

    def __init__(self, readings, options: ReplayOptions, broker: Broker, journaled: list[dict] = ()):
        self.readings, self.opt, self.broker = readings, options, broker
        self.result = ReplayResult()
        self.sent_at: dict[int, float] = {}
        self.reasons: set[wire.RefusalReason] = set()  # of the refusals so far (each printed once)
        for a in journaled:  # a resumed session: what was answered and refused before
            if "refused" in a:
                msg = wire.ScanRefusal(options.session, a["refused"], wire.RefusalReason(a["reason"]), a["detail"])
                self.result.refusals[msg.sequence] = msg
                self.reasons.add(msg.reason)
                continue
            self._accept(a["sequence"], a["step"], tuple(a["pose"]), tuple(a["covariance"]),
                         {"sequence": a["sequence"], "stamp": readings[a["sequence"]].stamp,
                          "latency_ms": a["latency_ms"], "trace": dict(a["trace"])})
        self.ended = 0
        self._advance()  # every scan below is answered (cumulatively) or refused
        self.result.sent = self.first = self.ended
        self.journal = (Journal(options.journal, options.session, append=bool(journaled))
                        if options.journal else None)
        self.last_progress = time.monotonic()
        self.last_resend = 0.0
        self.outage: tuple[float, float] | None = None  # (lost, back) of the last outage, until answered again
        self.bar = tqdm(total=len(readings), unit="scan", disable=not options.progress, leave=True,
                        dynamic_ncols=True)
        self.start = time.monotonic()
        self.maps = MapAssembler(options.session)
        self.unplaced_map_bytes = 0  # map replies before the first pose reply

    def send(self, i: int) -> None:
        self.sent_at[i] = time.monotonic()  # before publishing: the confirm wait is latency too
        self.result.sent += 1  # sent, as far as a reconnection's resending goes
        self.bar.update(1)
        try:
            self._publish(i)
        except BrokerLost as e:
            self.reconnect(e)

    def _publish(self, i: int) -> None:
        self.broker.publish(wire.encode(wire.ScanFrame(self.opt.session, i, self.readings[i])), i)

    def unanswered(self) -> list[int]:
        """The scans sent that are neither answered nor refused (lossless: the window)."""
        res = self.result
        return [i for i in range(self.ended, res.sent) if i not in res.refusals]

    def _advance(self) -> None:
        """Moves `ended` past the scans a pose reply answers (every one up to its sequence) and
        those refused."""
        res = self.result
        self.ended = max(self.ended, res.last_answered + 1)
        while self.ended in res.refusals:
            self.ended += 1

    def resend(self) -> None:
        """Sends the unanswered scans again (lossless): the cloud discards those it has taken."""
        if self.opt.rate != "lossless":
            return
        for i in self.unanswered():
            self._publish(i)
            self.result.resent += 1
        self.last_resend = time.monotonic()

    def reconnect(self, cause: BrokerLost) -> None:
        """Connects again with bounded backoff, at most `timeout` seconds, and resends what is
        unanswered; a GatewayError (the run ends, partial) when the broker stays away."""
        lost = time.monotonic()
        log.warning("%s; reconnecting (for up to %g s)", cause, self.opt.timeout)
        for attempt in itertools.count():
            time.sleep(RECONNECT_DELAYS[min(attempt, len(RECONNECT_DELAYS) - 1)])
            try:
                self.broker.connect()
                self.resend()
                break
            except GatewayError as e:  # still away (BrokerLost: lost again while resending)
                if time.monotonic() - lost > self.opt.timeout:
                    raise GatewayError(f"{cause}; the broker did not come back within "
                                       f"--timeout {self.opt.timeout:g} s ({e})") from None
        self.result.reconnects += 1
        self.last_progress = time.monotonic()  # the cloud redoes what the outage cost
        self.outage = (lost, self.last_progress)
        log.warning("reconnected to the broker after %.1f s%s", self.last_progress - lost,
                    f"; sent the {len(self.unanswered())} unanswered scans again"
                    if self.opt.rate == "lossless" and len(self.unanswered()) else "")

    def absorb(self, seconds: float) -> None:
        try:
            replies = self.broker.poll(seconds)
        except BrokerLost as e:
            self.reconnect(e)
            replies = []
        for arrived, body in replies:
            self._reply(arrived, body)
        for w in self.opt.watchers:
            w.flush()
        res = self.result
        elapsed = time.monotonic() - self.start
        self.bar.set_postfix(answered=res.answered, refused=len(res.refusals), dropped=res.dropped(),
                             malformed=res.malformed, rate=f"{res.answered / elapsed if elapsed > 0 else 0:.1f}/s",
                             refresh=False)

    def _reply(self, now: float, body: bytes) -> None:
        res = self.result
        try:
            msg = wire.decode(body)
        except wire.WireFormatError as e:
            res.malformed += 1
            log.debug("malformed reply: %s", e)
            return
        if msg.session != self.opt.session:
            res.ignored += 1
        elif isinstance(msg, wire.PoseReply):
            if not self._open(msg.sequence):
                res.ignored += 1
                return
            timing = {"sequence": msg.sequence, "stamp": self.readings[msg.sequence].stamp,
                      "latency_ms": (now - self.sent_at[msg.sequence]) * 1e3, "trace": dict(msg.timings)}
            self._accept(msg.sequence, msg.step, msg.pose, msg.covariance, timing)
            self._advance()
            if self.outage:
                log.warning("answered again %.1f s after the broker went (%.1f s after reconnecting)",
                            now - self.outage[0], now - self.outage[1])
                self.outage = None
            if self.journal:
                self.journal.answer(msg.sequence, msg.step, msg.pose, msg.covariance, timing)
            if self.unplaced_map_bytes:
                res.map_bytes[msg.sequence] = self.unplaced_map_bytes
                self.unplaced_map_bytes = 0
            counts = {"answered": res.answered, "dropped": res.dropped(), "sent": res.sent,
                      "malformed": res.malformed, "refused": len(res.refusals)}
            for w in self.opt.watchers:
                w.pose(msg.sequence, msg.step, msg.pose, msg.covariance, res.timings[-1]["trace"],
                       self.readings[msg.sequence], counts)
            self.last_progress = now
        elif isinstance(msg, wire.ScanRefusal):
            self._refusal(now, msg)
        elif isinstance(msg, (wire.MapReply, wire.MapChanges)):
            self._map(msg, len(body))
        elif isinstance(msg, wire.TrajectoryReply):
            if len(msg.sequences) and int(msg.sequences[-1]) >= res.sent:
                res.ignored += 1  # covers a scan that was not sent
            elif res.trajectory is None or _newer(msg, res.trajectory):
                res.trajectory = msg
                for w in self.opt.watchers:
                    w.trajectory(msg.poses.tolist())
        else:
            res.ignored += 1  # a scan frame on the reply queue

    def _open(self, sequence: int) -> bool:
        """Whether a scan was sent and is neither answered nor refused: what a reply may end."""
        res = self.result
        return sequence in self.sent_at and sequence not in res.poses and sequence not in res.refusals

    def _refusal(self, now: float, msg: wire.ScanRefusal) -> None:
        """The end of a scan the cloud will never take: out of the window, never sent again; the
        first refusal of each reason is printed (the detail holds no control characters)."""
        res = self.result
        if not self._open(msg.sequence):
            res.ignored += 1
            return
        res.refusals[msg.sequence] = msg
        if self.journal:
            self.journal.refusal(msg)
        if msg.reason not in self.reasons:
            self.reasons.add(msg.reason)
            log.warning("cloud refused scan %d (%s): %s", msg.sequence, msg.reason.value, msg.detail)
        self._advance()
        self.last_progress = now

    def end_refusals(self) -> None:
        """At the end: one line with the counts, and a run with refused scans marked partial."""
        res = self.result
        if not res.refusals:
            return
        log.warning("the cloud refused %d scans: %s; they have no pose in the outputs", len(res.refusals),
                    ", ".join(f"{reason} {e['count']} (the first: scan {e['first']})"
                              for reason, e in res.refused.items()))
        why = res.refusal_reason()
        res.partial = why if res.partial is None else f"{res.partial}; {why}"

    def _accept(self, sequence: int, step: int, pose: Pose, covariance, timing: dict) -> None:
        res = self.result
        res.poses[sequence] = pose
        res.last_step = max(res.last_step, step)
        res.covariances[sequence] = covariance
        res.timings.append(timing)

    def _map(self, msg: wire.MapReply | wire.MapChanges, size: int) -> None:
        """Assembles and acknowledges a map reply; its bytes go to the newest answered reading."""
        res = self.result
        res.map_bytes_log.append(size)
        if res.last_answered >= 0:
            res.map_bytes[res.last_answered] = res.map_bytes.get(res.last_answered, 0) + size
        else:
            self.unplaced_map_bytes += size
        assembled, ack = self.maps.accept(msg)
        res.map_gaps = self.maps.gaps
        if assembled is not None and (res.map is None or assembled.step >= res.map.step):
            res.map = assembled
            for w in self.opt.watchers:
                w.map(assembled)
        if not self.opt.whole_maps:
            try:
                self.broker.publish_ack(wire.encode(ack))
            except BrokerLost as e:
                self.reconnect(e)  # that acknowledgement is lost: the next changes ask for a whole map

    def missing_final(self) -> list[str]:
        """What has not yet arrived at least as new as the last pose: "map", "trajectory" (a
        settled one: the cloud settles a session's trajectory when its steps stop)."""
        res = self.result
        missing = [what for what, reply in (("map", res.map), ("trajectory", res.trajectory))
                   if reply is None or reply.step < res.last_step]
        if "trajectory" not in missing and not res.trajectory.settled:
            missing.append("settled trajectory")
        return missing

    def in_flight(self) -> int:
        return len(self.unanswered())

    def wait_for_reply(self, why: str) -> None:
        """Polls briefly; resends the unanswered scans after `resend_after` seconds without a
        reply; raises when nothing came for the whole timeout."""
        self.absorb(0.1)
        now = time.monotonic()
        if now - max(self.last_progress, self.last_resend) > self.opt.resend_after:
            log.info("no reply for %g s: sending the %d unanswered scans again",
                     self.opt.resend_after, len(self.unanswered()))
            try:
                self.resend()
            except BrokerLost as e:
                self.reconnect(e)
        if time.monotonic() - self.last_progress > self.opt.timeout:
            res = self.result
            raise GatewayError(
                f"the cloud stopped answering: no reply for {self.opt.timeout:g} s while {why} "
                f"(sent {res.sent}, answered {res.answered}); is the topology consuming "
                f"{scan_queue(self.opt.session)}?")


def replay(readings: list[LaserReading], options: ReplayOptions) -> ReplayResult:
    if not readings:
        raise GatewayError("no readings to replay")
    return _run(readings, options, _stream)


def replay_live(source: Iterator[LaserReading | None], options: ReplayOptions,
                readings: list[LaserReading]) -> ReplayResult:
    """Streams readings as `source` yields them (None: nothing new yet), appending each to
    `readings`, in real time: the cloud drops what arrives while it is busy."""
    return _run(readings, replace(options, rate="realtime"), lambda s: _stream_live(s, source))


def _first_connection(options: ReplayOptions, scans: str, replies: str) -> Broker:
    """The session's broker connection. A broker away when the replay starts (restarting) is
    tried again with the reconnection's backoff for up to `timeout` seconds, as one lost later
    would be; refused credentials or certificates end the replay at once."""
    since = time.monotonic()
    for attempt in itertools.count():
        try:
            return Broker(options.broker_url, scans, replies, options.connect_timeout,
                          None if options.whole_maps else ack_queue(options.session))
        except BrokerUnreachable as e:
            if time.monotonic() - since > options.timeout:
                raise GatewayError(f"{e}; not reachable within --timeout {options.timeout:g} s") from None
            if attempt == 0:
                log.warning("%s; trying again for up to %g s", e, options.timeout)
            time.sleep(RECONNECT_DELAYS[min(attempt, len(RECONNECT_DELAYS) - 1)])


def _run(readings: list[LaserReading], options: ReplayOptions, drive) -> ReplayResult:
    if options.rate not in RATES:
        raise GatewayError(f"unknown rate {options.rate!r} (choose {', '.join(RATES)})")
    if options.window < 1:
        raise GatewayError("--window must be at least 1")
    if not options.speed > 0 or options.speed == float("inf"):
        raise GatewayError("--speed must be a positive number")
    if options.resend_after <= 0:
        raise GatewayError("--resend-after must be above 0 seconds")
    sq, rq = scan_queue(options.session), reply_queue(options.session)
    broker = _first_connection(options, sq, rq)
    registration = None
    try:
        journaled = journal.load(options.journal, options.session) if options.resume else []
        if journaled:
            answered = [a["sequence"] for a in journaled if "refused" not in a]
            log.warning("resuming session %s after its %d answered readings (the last: %s) and %d refused",
                        options.session, len(answered), max(answered, default="none"),
                        len(journaled) - len(answered))
        if options.zk:
            registration = Registration(options.zk, record(options.session, redact(options.broker_url), sq, rq,
                                                           options.rate), options.connect_timeout,
                                        take_over=options.resume, digest=options.zk_digest)
        s = _Session(readings, options, broker, journaled)
        try:
            drive(s)
        except (GatewayError, KeyboardInterrupt) as e:
            # nothing thrown away: what was answered is still the user's, marked partial
            if s.result.answered == 0:
                raise
            s.result.partial = str(e) if isinstance(e, GatewayError) else "interrupted"
        finally:
            s.bar.close()
            if s.journal:
                s.journal.close(complete=s.result.partial is None and not s.result.refusals)
        s.end_refusals()
        s.result.elapsed = time.monotonic() - s.start
        s.result.reregistered = registration.reregistered if registration else 0
        return s.result
    finally:
        if registration:
            registration.close()
        broker.close()


def _stream(s: _Session) -> None:
    opt, n = s.opt, len(s.readings)
    t0_wall, t0_rec = time.monotonic(), s.readings[s.first].stamp
    for i in range(s.first, n):
        if i in s.result.refusals:
            continue  # refused before a --resume: the cloud will never take it
        if opt.rate != "lossless" and i == s.first + 1:
            # the recording's clock (at max rate, the stream) starts when the cloud has answered
            # the first scan: scans sent while a topology is still starting would only wait in
            # the broker, to be dropped unprocessed when it is ready
            while s.ended == s.first:
                s.wait_for_reply("waiting for the first answer")
            t0_wall, t0_rec = time.monotonic(), s.readings[i].stamp
        if opt.rate == "lossless":
            while s.in_flight() >= opt.window:
                s.wait_for_reply(f"waiting to send scan {i}")
        elif opt.rate == "realtime":
            due = t0_wall + (s.readings[i].stamp - t0_rec) / opt.speed
            while (left := due - time.monotonic()) > 0:
                s.absorb(min(left, 0.05))
        s.send(i)
        s.absorb(0)
    _finish(s)


def _stream_live(s: _Session, source: Iterator[LaserReading | None]) -> None:
    for reading in source:
        if reading is None:
            s.absorb(0)
            continue
        s.readings.append(reading)
        s.bar.total = len(s.readings)
        s.send(len(s.readings) - 1)
        s.absorb(0)
    if not s.readings:
        raise GatewayError("no readings arrived")
    _finish(s)


def _finish(s: _Session) -> None:
    """After the last scan: the last replies, then the final map and trajectory."""
    opt, n = s.opt, len(s.readings)
    s.last_progress = max(s.last_progress, time.monotonic())
    while s.ended < n:  # every scan answered or refused
        if opt.rate == "lossless":
            s.wait_for_reply("waiting for the last replies")
        else:
            s.absorb(0.1)
            if time.monotonic() - s.last_progress > opt.timeout:
                break  # realtime / max: what did not come back was dropped
    if s.result.answered == 0 and s.result.refusals:
        raise GatewayError(f"the cloud answered none of the {n} scans: {s.result.refusal_reason()}")
    if s.result.answered == 0:
        raise GatewayError(f"the cloud answered none of the {n} scans within {opt.timeout:g} s; "
                           f"is the topology consuming {scan_queue(opt.session)}?")
    end = time.monotonic() + opt.linger
    while s.missing_final() and (left := end - time.monotonic()) > 0:
        s.absorb(min(left, 0.1))
    for w in opt.watchers:
        w.flush(force=True)
    if missing := s.missing_final():
        log.warning("no %s reply of step >= %d (the last pose's) within --linger %g s; writing what "
                    "arrived", " and no ".join(missing), s.result.last_step, opt.linger)


def _newer(reply: wire.TrajectoryReply, kept: wire.TrajectoryReply) -> bool:
    """Whether a trajectory reply replaces the kept one: of a later step, or of the same step and
    settled (a provisional one does not undo the settling of its step)."""
    return reply.step > kept.step or (reply.step == kept.step and (reply.settled or not kept.settled))


def trajectory(readings: list[LaserReading], poses: dict[int, Pose]) -> list[Pose]:
    """The online (filtered) trajectory, a pose for every reading: the reply's pose where
    answered; elsewhere the nearest earlier answered pose composed with the odometry motion since,
    `last ⊕ (odom_i ⊖ odom_last)` (before the first answer: the first answered pose composed with
    the motion back to it)."""
    if not poses:
        raise GatewayError("no pose replies: no trajectory")
    anchor = min(poses)
    out = []
    for i, r in enumerate(readings):
        if i in poses:
            anchor = i
            out.append(poses[i])
        else:
            out.append(oplus(poses[anchor], ominus(r.odometry, readings[anchor].odometry)))
    return out


def smoothed_trajectory(readings: list[LaserReading], online: list[Pose],
                        reply: wire.TrajectoryReply | None) -> list[Pose]:
    """The cloud's smoothed trajectory where it reaches, the online one elsewhere: a reading the
    reply covers gets the reply's pose; one it skips between covered ones the previous covered
    pose ⊕ (odom_i ⊖ odom_previous); before its first and after its last covered sequence, the
    online pose."""
    out = list(online)
    if reply is None or len(reply.sequences) == 0:
        return out
    covered = dict(reply.items())
    first, last = int(reply.sequences[0]), min(int(reply.sequences[-1]), len(readings) - 1)
    anchor = first
    for i in range(first, last + 1):
        if i in covered:
            anchor = i
            out[i] = covered[i]
        else:
            out[i] = oplus(covered[anchor], ominus(readings[i].odometry, readings[anchor].odometry))
    return out


def write_outputs(directory: Path, readings: list[LaserReading], result: ReplayResult,
                  ros_bag: Path | None = None) -> list[str]:
    """The run's outputs; of a partial run, those of the readings up to the last one answered. A
    refused reading has no pose: it is in none of them."""
    directory.mkdir(parents=True, exist_ok=True)
    if result.partial is not None:
        readings = readings[:result.last_answered + 1]
    online = trajectory(readings, result.poses)
    poses = smoothed_trajectory(readings, online, result.trajectory)
    kept = [i for i in range(len(readings)) if i not in result.refusals]
    stamps = [readings[i].stamp for i in kept]
    write_tum(directory / "trajectory.tum", stamps, [poses[i] for i in kept])
    write_tum(directory / "trajectory_online.tum", stamps, [online[i] for i in kept])
    rows = [dict(row, map_bytes=result.map_bytes.get(row["sequence"]))
            for row in sorted(result.timings, key=lambda row: row["sequence"])]
    write_timings(directory / "timings.csv", rows)
    written = ["trajectory.tum", "trajectory_online.tum", "timings.csv"]
    if result.map is not None and write_map(directory, result.map):
        written += ["map.pgm", "map.yaml", "map.png"]
    else:
        log.warning("the cloud sent no map (or an empty one): no map.pgm written")
    if ros_bag is not None:
        covariances = {k: result.covariances[i] for k, i in enumerate(kept) if i in result.covariances}
        write_ros_bag(ros_bag, [readings[i] for i in kept], [poses[i] for i in kept], covariances, result.map)
        written.append(str(ros_bag))
    return written
