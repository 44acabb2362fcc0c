"""Command line: `python -m stormslam_gateway convert|degrade|replay|info ...`. Errors print one line on
stderr and exit with status 2."""

import argparse
import json
import logging
import math
import os
import sys
from pathlib import Path

from . import zk_digest
from .bag import BagOptions
from .carmen import write_carmen
from .degrade import DegradeOptions, degrade
from .errors import GatewayError, PartialRun
from .foxglove_feed import FoxgloveFeed
from .inputs import InputOptions, load_readings
from .live import LiveFeed, LiveView, parse_address, publish_outputs
from .outputs import check_output_file, prepare_directory
from .pairing import MODES
from .replay import RATES, ReplayOptions, replay, replay_live, write_outputs
from .session import check_session, new_session
from .wire import ScanFrame, WireFormatError, write_scan_file
from .zenoh_source import DEFAULT_ENDPOINT, LiveOptions, ZenohFeed, ZenohSource

log = logging.getLogger("stormslam_gateway")
WIRE_SUFFIXES = (".bin", ".sslm")  # convert's output: these are wire scan files, the rest CARMEN logs


def _input_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", type=Path, help="ROS1 bag, ROS2 bag (directory, .mcap, .db3), CARMEN log, Simbad CSV or wire scan file (recognised by content)")
    p.add_argument("--scan-topic", help="sensor_msgs/LaserScan topic (default: auto-detect)")
    p.add_argument("--odom-topic", help='nav_msgs/Odometry topic, or "tf" for tf odom→base_link (default: auto-detect)')
    p.add_argument("--odom-frame", default="odom")
    p.add_argument("--base-frame", default="base_link")
    p.add_argument("--pairing", choices=MODES, default="latest",
                   help="odometry for a scan: latest at or before its stamp (default), or interpolated")


def _output_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("out", type=Path, help="output: *.bin or *.sslm = wire scan file, anything else = CARMEN log")
    p.add_argument("--carmen-message", choices=("auto", "FLASER", "ROBOTLASER1"), default="auto",
                   help="CARMEN message type; auto = FLASER when the beams fit its implied angles, else ROBOTLASER1")
    p.add_argument("--session", help="session id written into wire frames")


def _load(args):
    bag = BagOptions(args.scan_topic, args.odom_topic, args.odom_frame, args.base_frame)
    return load_readings(args.input, InputOptions(bag, args.pairing))


def _write_readings(out: Path, readings, args, comment: str = "written by stormslam convert") -> str:
    """Writes a wire scan file (by suffix) or a CARMEN log (headed by `# comment`); returns what it
    wrote."""
    if out.suffix.lower() in WIRE_SUFFIXES:
        session = check_session(args.session or new_session(args.input))
        try:
            write_scan_file(out, [ScanFrame(session, i, r) for i, r in enumerate(readings)])
        except WireFormatError as e:
            raise GatewayError(f"cannot encode {args.input}: {e}") from None
        return "wire scan file"
    return write_carmen(out, readings, args.carmen_message, comment) + " CARMEN log"


def cmd_convert(args) -> None:
    check_output_file(args.out)
    readings = _load(args)
    kind = _write_readings(args.out, readings, args)
    print(f"wrote {len(readings)} readings to {args.out} ({kind})", file=sys.stderr)


def cmd_degrade(args) -> None:
    check_output_file(args.out)
    options = DegradeOptions(turn_slip=args.turn_slip, turn_rate=args.turn_rate, scale_error=args.scale_error,
                             drift=math.radians(args.drift) / 60, reverse_sign_loss=args.reverse_sign_loss,
                             dropout=args.dropout, dropout_every=args.dropout_every,
                             time_offset=args.time_offset, offset_max_speed=args.offset_max_speed,
                             offset_max_turn_rate=args.offset_max_turn_rate, seed=args.seed)
    readings, report = degrade(_load(args), options)
    kind = _write_readings(args.out, readings, args, f"written by stormslam degrade from {args.input.name}: {options.describe()}")
    print(f"wrote {len(readings)} readings with degraded odometry to {args.out} ({kind}): {report.summary()}",
          file=sys.stderr)


def _broker_url(args) -> str:
    url = args.broker or os.environ.get("STORMSLAM_BROKER_URL")
    if not url:
        raise GatewayError("no broker: give --broker amqp://USER:PASS@HOST:PORT/VHOST or set STORMSLAM_BROKER_URL")
    # the outputs are checked before the replay, which may take long and cannot be repeated live
    prepare_directory(args.out)
    if args.ros_bag is not None and args.ros_bag.exists():
        raise GatewayError(f"{args.ros_bag} exists: the output bag must be a new path")
    return url


def _watchers(args, total: int, source: str) -> list:
    """The live outputs the flags ask for: the page (--view) and Foxglove (--foxglove)."""
    watchers = []
    if args.view:
        view = LiveView(*parse_address(args.view))
        watchers.append(LiveFeed(view, total, source))
        print(f"live page: {view.url}", file=sys.stderr)
    if args.foxglove is not None:
        host, port = parse_address(args.foxglove, "--foxglove")
        fox = FoxgloveFeed(host, port)
        watchers.append(fox)
        print(f"Foxglove: ws://{host}:{fox.port}", file=sys.stderr)
    return watchers


def _options(args, url: str, session: str, watchers: list) -> ReplayOptions:
    return ReplayOptions(broker_url=url, session=session, zk=args.zk,
                         zk_digest=zk_digest.from_environment() if args.zk else None, rate=args.rate,
                         speed=getattr(args, "speed", 1.0), window=args.window,
                         journal=args.out, resume=getattr(args, "resume", None) is not None,
                         timeout=args.timeout, resend_after=args.resend_after, linger=args.linger,
                         progress=not args.no_progress and sys.stderr.isatty(), whole_maps=args.whole_maps,
                         watchers=tuple(watchers))


def _close(watchers) -> None:
    for w in watchers:
        w.close()


def _report(args, readings, result, session: str) -> None:
    written = write_outputs(args.out, readings, result, args.ros_bag)
    maps, map_bytes = result.map_replies
    run = {"session": session, "input": str(getattr(args, "input", "live")), "rate": args.rate,
           "sent": result.sent, "answered": result.answered, "refused": result.refused,
           "dropped": result.dropped(final=True), "steps": result.last_step + 1, "malformed": result.malformed, "ignored": result.ignored,
           "reconnects": result.reconnects,
           "resent": result.resent, "reregistered": result.reregistered, "map_replies": maps,
           "map_bytes": map_bytes, "elapsed_s": round(result.elapsed, 3),
           "partial": result.partial is not None, "reason": result.partial, "outputs": written}
    (args.out / "run.json").write_text(json.dumps(run, indent=2) + "\n")
    print(f"sent {result.sent}, answered {result.answered}, refused {len(result.refusals)}, "
          f"dropped {result.dropped(final=True)}, processed {result.last_step + 1}, malformed replies {result.malformed}, ignored {result.ignored}, "
          f"{maps} map replies of {map_bytes} bytes ({map_bytes / max(maps, 1):.0f} per map), "
          f"{result.answered / max(result.elapsed, 1e-9):.1f} replies/s; wrote {', '.join(written)}, "
          f"run.json to {args.out}", file=sys.stderr)
    if args.rate != "lossless" and (dropped := result.dropped(final=True)):
        print(f"stormslam: warning: overloaded: {dropped} scans dropped unanswered (the cloud keeps only the "
              f"newest of the readings its update gate selects while it is busy); the filter processed "
              f"{result.last_step + 1} readings, fewer than a lossless run, and the map is that of a filter "
              f"updating less often (lossless: --rate lossless)", file=sys.stderr)
    if result.partial is not None:
        raise PartialRun(f"partial run ({result.partial}); the outputs in {args.out} cover the "
                         f"{result.answered} scans answered")


def cmd_replay(args) -> None:
    url = _broker_url(args)
    readings = _load(args)
    if args.resume is not None and args.session is not None:
        raise GatewayError("--resume names the session: no --session with it")
    session = check_session(args.resume or args.session or new_session(args.input))
    watchers = _watchers(args, len(readings), str(args.input))
    print(f"session {session}: replaying {len(readings)} readings ({args.rate})", file=sys.stderr)
    try:
        result = replay(readings, _options(args, url, session, watchers))
    finally:
        _close(watchers)
    _report(args, readings, result, session)


def cmd_live(args) -> None:
    url = _broker_url(args)
    session = check_session(args.session or new_session(Path("live")))
    source = ZenohSource(LiveOptions(endpoint=args.zenoh, scan_topic=args.scan,
                                     odom_topic=None if args.tf else args.odom, namespace=args.namespace,
                                     idle=args.idle, duration=args.duration))
    readings: list = []
    try:
        watchers = _watchers(args, 0, f"zenoh {args.zenoh}") + ([ZenohFeed(source)] if args.publish else [])
        print(f"session {session}: mapping what arrives over Zenoh from {args.zenoh} (keys "
              f"{', '.join(source.keys)}) until {args.idle:g} s without a scan", file=sys.stderr)
        try:
            result = replay_live(source.readings(), _options(args, url, session, watchers), readings)
        finally:
            _close(watchers)
    finally:
        source.close()
    if source.undecodable or source.without_odometry or source.overflow:
        print(f"live input: {source.undecodable} samples not decoded, {source.without_odometry} scans "
              f"before any odometry, {source.overflow} samples dropped (queue full)", file=sys.stderr)
    _report(args, readings, result, session)


def cmd_view(args) -> None:
    view = LiveView(args.host, args.port)
    n = publish_outputs(view, args.directory)
    print(f"live page of {args.directory} ({n} readings): {view.url} (Ctrl-C stops)", file=sys.stderr)
    try:
        view.closing.wait(args.seconds)
    finally:
        view.close()


def cmd_info(args) -> None:
    readings = _load(args)
    r = readings[0]
    print(f"{len(readings)} readings, {r.beam_count} beams, stamps {r.stamp:.6f}..{readings[-1].stamp:.6f} s, "
          f"angle_min {r.angle_min:.6f}, increment {r.angle_increment:.6f}, range {r.range_min:g}..{r.range_max:g} m, "
          f"mounting {tuple(round(v, 6) for v in r.mounting)}")


def _session_args(p: argparse.ArgumentParser) -> None:
    """The options of a session with the cloud: broker, discovery, pacing, outputs, live outputs."""
    p.add_argument("--broker", help="AMQP URL (default: $STORMSLAM_BROKER_URL)")
    p.add_argument("--zk", help="ZooKeeper connect string; registers the gateway for the spout to discover "
                                "(with a digest ACL when $STORMSLAM_ZK_DIGEST or $STORMSLAM_ZK_DIGEST_FILE is set)")
    p.add_argument("--window", type=int, default=2, help="lossless: scans in flight at most (default 2)")
    p.add_argument("--timeout", type=float, default=30.0,
                   help="seconds without a reply, or without the broker, before giving up (default 30)")
    p.add_argument("--resend-after", type=float, default=5.0, metavar="S",
                   help="lossless: send the unanswered scans again after S seconds without a reply "
                        "(default 5; the cloud discards a scan it has taken)")
    p.add_argument("--linger", type=float, default=30.0,
                   help="after the last pose, at most this many seconds to wait for the final map and "
                        "settled trajectory replies (default 30)")
    p.add_argument("--session", help="session id (default: <input>-<UTC time>-<pid>)")
    p.add_argument("--out", type=Path, default=Path("out"), help="output directory (default ./out)")
    p.add_argument("--ros-bag", type=Path, help="also write a ROS2 (mcap) bag: /map, /pose, /scan, tf map→odom→base_link→laser")
    p.add_argument("--whole-maps", action="store_true",
                   help="acknowledge no maps, so that every map arrives whole (as in wire version 1)")
    p.add_argument("--view", metavar="[HOST:]PORT",
                   help="serve the live page while replaying (host default 127.0.0.1; port 0 = any free)")
    p.add_argument("--foxglove", metavar="[HOST:]PORT", nargs="?", const="8765",
                   help="stream the session over the Foxglove WebSocket protocol (default 127.0.0.1:8765)")
    p.add_argument("--no-progress", action="store_true")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="stormslam_gateway", description="stormslam gateway: the robot side")
    p.add_argument("-v", "--verbose", action="store_true")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("convert", help="write a CARMEN log or wire scan file (.bin) from any input")
    _input_args(c)
    _output_args(c)
    c.set_defaults(run=cmd_convert)
    d = sub.add_parser("degrade", help="a copy of an input with degraded odometry (robustness benchmarks)")
    _input_args(d)
    _output_args(d)
    d.add_argument("--turn-slip", type=float, default=0.0, metavar="F",
                   help="fraction of an in-place turn's rotation left out of the odometry (0..1)")
    d.add_argument("--turn-rate", type=float, default=3.0, metavar="RAD_PER_M",
                   help="an increment is an in-place turn above this rotation per metre travelled (default 3)")
    d.add_argument("--scale-error", type=float, default=0.0, metavar="E",
                   help="translations reported (1 + E) times as long (0.05 = 5%% too long)")
    d.add_argument("--drift", type=float, default=0.0, metavar="DEG_PER_MIN", help="heading drift")
    d.add_argument("--reverse-sign-loss", action="store_true",
                   help="backward motion reported as forward motion")
    d.add_argument("--dropout", type=float, default=0.0, metavar="S",
                   help="odometry frozen for S seconds at a time (the motion meanwhile is lost)")
    d.add_argument("--dropout-every", type=float, default=60.0, metavar="S",
                   help="mean gap between dropouts, exponentially distributed (default 60)")
    d.add_argument("--time-offset", type=float, default=0.0, metavar="S",
                   help="each scan gets the odometry of S seconds after its stamp (negative: before)")
    d.add_argument("--offset-max-speed", type=float, default=math.inf, metavar="M_PER_S",
                   help="--time-offset on a clock that never has the odometry move faster than this "
                        "(for stamps that are arrival times; default: the stamps as they are)")
    d.add_argument("--offset-max-turn-rate", type=float, default=math.inf, metavar="RAD_PER_S",
                   help="the same for rotation")
    d.add_argument("--seed", type=int, default=1, help="seed of the dropout times (default 1)")
    d.set_defaults(run=cmd_degrade)
    r = sub.add_parser("replay", help="stream an input to the cloud through a broker and write the results")
    _input_args(r)
    r.add_argument("--rate", choices=RATES, default="lossless")
    r.add_argument("--speed", type=float, default=1.0, metavar="X",
                   help="realtime: replay X times as fast as recorded (default 1)")
    r.add_argument("--resume", metavar="SESSION",
                   help="go on with SESSION, interrupted (killed, cut off) before its end, from its last "
                        "answered reading: give the same input and --out; the cloud still holds the "
                        "session while the gateway is back within its --session-grace (default 10 s)")
    _session_args(r)
    r.set_defaults(run=cmd_replay)
    z = sub.add_parser("live", help="map a running ROS 2 system bridged with zenoh-bridge-ros2dds")
    z.add_argument("--zenoh", metavar="ENDPOINT", default=DEFAULT_ENDPOINT,
                   help=f"the bridge's Zenoh endpoint (default {DEFAULT_ENDPOINT}; no scouting)")
    z.add_argument("--scan", default="/scan", help="sensor_msgs/LaserScan topic (default /scan)")
    odom = z.add_mutually_exclusive_group()
    odom.add_argument("--odom", default="/odom", help="nav_msgs/Odometry topic (default /odom)")
    odom.add_argument("--tf", action="store_true", help="odometry from tf odom→base_link instead")
    z.add_argument("--namespace", default="", help="the bridge's namespace, if it has one")
    z.add_argument("--idle", type=float, default=10.0, help="stop after this many seconds without a scan (default 10)")
    z.add_argument("--duration", type=float, help="stop after this many seconds")
    z.add_argument("--publish", action="store_true", help="publish /map and tf map→odom back to the robot")
    _session_args(z)
    z.set_defaults(run=cmd_live, rate="realtime")
    v = sub.add_parser("view", help="serve the live page over a finished run's outputs")
    v.add_argument("directory", type=Path, help="an output folder (map.pgm, map.yaml, trajectory.tum, timings.csv)")
    v.add_argument("--port", type=int, default=8080, help="default 8080; 0 = any free port")
    v.add_argument("--host", default="127.0.0.1", help="interface to listen on (default the loopback)")
    v.add_argument("--seconds", type=float, default=None, help="stop after this long (default: until Ctrl-C)")
    v.set_defaults(run=cmd_view)
    i = sub.add_parser("info", help="summarise an input")
    _input_args(i)
    i.set_defaults(run=cmd_info)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="stormslam: warning: %(message)s")
    try:
        args.run(args)
    except PartialRun as e:
        print(f"stormslam: {e}", file=sys.stderr)
        return 1
    except GatewayError as e:
        print(f"stormslam: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stormslam: interrupted", file=sys.stderr)
        return 130
    return 0
