"""Command line: `python -m stormslam_gateway convert|degrade|replay|info ...`. Errors print one line on
stderr and exit with status 2."""

import argparse
import logging
import math
import os
import sys
from pathlib import Path

from .bag import BagOptions
from .carmen import write_carmen
from .degrade import DegradeOptions, degrade
from .errors import GatewayError
from .inputs import InputOptions, load_readings
from .pairing import MODES
from .replay import RATES, ReplayOptions, replay, write_outputs
from .session import check_session, new_session
from .wire import ScanFrame, WireFormatError, write_scan_file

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
    readings = _load(args)
    kind = _write_readings(args.out, readings, args)
    print(f"wrote {len(readings)} readings to {args.out} ({kind})", file=sys.stderr)


def cmd_degrade(args) -> None:
    options = DegradeOptions(turn_slip=args.turn_slip, turn_rate=args.turn_rate, scale_error=args.scale_error,
                             drift=math.radians(args.drift) / 60, reverse_sign_loss=args.reverse_sign_loss,
                             dropout=args.dropout, dropout_every=args.dropout_every,
                             time_offset=args.time_offset, seed=args.seed)
    readings, report = degrade(_load(args), options)
    kind = _write_readings(args.out, readings, args, f"written by stormslam degrade from {args.input.name}: {options.describe()}")
    print(f"wrote {len(readings)} readings with degraded odometry to {args.out} ({kind}): {report.summary()}",
          file=sys.stderr)


def cmd_replay(args) -> None:
    url = args.broker or os.environ.get("STORMSLAM_BROKER_URL")
    if not url:
        raise GatewayError("no broker: give --broker amqp://USER:PASS@HOST:PORT/VHOST or set STORMSLAM_BROKER_URL")
    readings = _load(args)
    if args.ros_bag is not None and args.ros_bag.exists():
        raise GatewayError(f"{args.ros_bag} exists: the output bag must be a new path")
    session = check_session(args.session or new_session(args.input))
    opt = ReplayOptions(broker_url=url, session=session, zk=args.zk, rate=args.rate, window=args.window,
                        timeout=args.timeout, linger=args.linger,
                        progress=not args.no_progress and sys.stderr.isatty())
    print(f"session {session}: replaying {len(readings)} readings ({args.rate})", file=sys.stderr)
    result = replay(readings, opt)
    written = write_outputs(args.out, readings, result, args.ros_bag)
    print(f"sent {result.sent}, answered {result.answered}, dropped {result.dropped(final=True)}, "
          f"malformed replies {result.malformed}, ignored {result.ignored}, "
          f"{result.answered / result.elapsed:.1f} replies/s; wrote {', '.join(written)} to {args.out}",
          file=sys.stderr)


def cmd_info(args) -> None:
    readings = _load(args)
    r = readings[0]
    print(f"{len(readings)} readings, {r.beam_count} beams, stamps {r.stamp:.6f}..{readings[-1].stamp:.6f} s, "
          f"angle_min {r.angle_min:.6f}, increment {r.angle_increment:.6f}, range {r.range_min:g}..{r.range_max:g} m, "
          f"mounting {tuple(round(v, 6) for v in r.mounting)}")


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
    d.add_argument("--seed", type=int, default=1, help="seed of the dropout times (default 1)")
    d.set_defaults(run=cmd_degrade)
    r = sub.add_parser("replay", help="stream an input to the cloud through a broker and write the results")
    _input_args(r)
    r.add_argument("--broker", help="AMQP URL (default: $STORMSLAM_BROKER_URL)")
    r.add_argument("--zk", help="ZooKeeper connect string; registers the gateway for the spout to discover")
    r.add_argument("--rate", choices=RATES, default="lossless")
    r.add_argument("--window", type=int, default=2, help="lossless: scans in flight at most (default 2)")
    r.add_argument("--timeout", type=float, default=30.0, help="seconds without a reply before giving up (default 30)")
    r.add_argument("--linger", type=float, default=10.0,
                   help="after the last pose, at most this many seconds to wait for the final map and "
                        "trajectory replies (default 10)")
    r.add_argument("--session", help="session id (default: <input>-<UTC time>-<pid>)")
    r.add_argument("--out", type=Path, default=Path("out"), help="output directory (default ./out)")
    r.add_argument("--ros-bag", type=Path, help="also write a ROS2 (mcap) bag: /map, /pose, /scan, tf map→odom→base_link→laser")
    r.add_argument("--no-progress", action="store_true")
    r.set_defaults(run=cmd_replay)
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
    except GatewayError as e:
        print(f"stormslam: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("stormslam: interrupted", file=sys.stderr)
        return 130
    return 0
