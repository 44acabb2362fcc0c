"""The live page (docs/live-view.md): one static HTML/JS page (view/index.html) and a stream of
server-sent events from the gateway process, Python standard library only. A `LiveView` serves
them; `LiveFeed` turns what the replay receives into events, at most `STATUS_HZ` status events
and one map a second, so that watching never slows the replay down."""

import base64
import csv
import json
import logging
import math
import queue
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path

import numpy as np

from .errors import GatewayError
from .geometry import Pose, oplus
from .outputs import encode_png, map_image
from .reading import LaserReading
from .wire import MapReply

log = logging.getLogger(__name__)
STATUS_HZ = 10
MAP_PERIOD_S = 1.0
MAX_TRAJECTORY_POINTS = 4000
MAX_SCAN_POINTS = 360
KEEPALIVE_S = 10.0


def parse_address(text: str, option: str = "--view") -> tuple[str, int]:
    """`[HOST:]PORT`, the host defaulting to the loopback interface."""
    host, _, port = text.rpartition(":")
    try:
        number = int(port)
    except ValueError:
        raise GatewayError(f"{option} {text!r}: expected [HOST:]PORT") from None
    if not 0 <= number <= 65535:
        raise GatewayError(f"{option} {text!r}: port outside 0..65535")
    return host.strip("[]") or "127.0.0.1", number


class LiveView:
    """An HTTP server on its own threads: `/` the page, `/events` the event stream. Each event
    kind's newest value is kept, so a page opened late starts from the current state."""

    def __init__(self, host: str = "127.0.0.1", port: int = 0):
        self.latest: dict[str, str] = {}
        self.clients: list[queue.Queue] = []
        self.lock = threading.Lock()
        self.closing = threading.Event()
        page = resources.files(__package__).joinpath("view/index.html").read_bytes()
        view = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, fmt, *args):  # the page polls nothing; keep stderr quiet
                log.debug("view: " + fmt, *args)

            def do_GET(self):
                if self.path in ("/", "/index.html"):
                    self._send(200, "text/html; charset=utf-8", page)
                elif self.path == "/events":
                    view._stream(self)
                else:
                    self._send(404, "text/plain", b"not found\n")

            def _send(self, code, kind, body):
                self.send_response(code)
                self.send_header("Content-Type", kind)
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

        try:
            self.server = ThreadingHTTPServer((host, port), Handler)
        except OSError as e:
            raise GatewayError(f"--view {host}:{port}: cannot listen: {e.strerror or e}") from None
        self.server.daemon_threads = True
        self.thread = threading.Thread(target=self.server.serve_forever, name="live-view", daemon=True)
        self.thread.start()

    @property
    def address(self) -> tuple[str, int]:
        return self.server.server_address[:2]

    @property
    def url(self) -> str:
        host, port = self.address
        return f"http://{host}:{port}/"

    def publish(self, kind: str, data: dict) -> None:
        text = f"event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"
        with self.lock:
            self.latest[kind] = text
            for q in self.clients:
                if q.qsize() < 64:  # a stalled page loses events, never the replay's time
                    q.put(text)

    def _stream(self, handler: BaseHTTPRequestHandler) -> None:
        q: queue.Queue = queue.Queue()
        with self.lock:
            for text in self.latest.values():
                q.put(text)
            self.clients.append(q)
        try:
            handler.send_response(200)
            handler.send_header("Content-Type", "text/event-stream")
            handler.send_header("Cache-Control", "no-cache")
            handler.end_headers()
            while not self.closing.is_set():
                try:
                    text = q.get(timeout=KEEPALIVE_S)
                except queue.Empty:
                    text = ": keepalive\n\n"
                handler.wfile.write(text.encode())
                handler.wfile.flush()
        except (BrokenPipeError, ConnectionResetError):
            pass  # the page went away
        finally:
            with self.lock:
                self.clients.remove(q)

    def close(self) -> None:
        self.closing.set()
        with self.lock:
            for q in self.clients:
                q.put(": bye\n\n")
        self.server.shutdown()
        self.server.server_close()


def map_event(m: MapReply) -> dict:
    """The map as a PNG of its trinary picture (first row = highest y) and where it lies."""
    return {"step": m.step, "width": m.width, "height": m.height, "resolution": m.resolution,
            "origin": [m.origin_x, m.origin_y],
            "png": base64.b64encode(encode_png(map_image(m), level=1)).decode()}


def thin(points: list, limit: int) -> list:
    """At most `limit` of the points, evenly spaced, the last one kept."""
    if len(points) <= limit:
        return points
    stride = math.ceil(len(points) / limit)
    return points[::stride] + ([points[-1]] if (len(points) - 1) % stride else [])


def ellipse(covariance) -> list[float]:
    """Semi-axes (1 σ, m) and the angle of the major one (rad) of the x-y covariance."""
    c = np.array(covariance, dtype=float).reshape(3, 3)[:2, :2]
    values, vectors = np.linalg.eigh((c + c.T) / 2)
    values = np.clip(values, 0.0, None)
    return [math.sqrt(values[1]), math.sqrt(values[0]), math.atan2(vectors[1, 1], vectors[0, 1])]


def scan_points(reading: LaserReading, pose: Pose) -> list[list[float]]:
    """The beams' end points in the map frame (returns within the laser's limits only)."""
    r = reading.ranges.astype(np.float64)
    angles = reading.angle_min + reading.angle_increment * np.arange(len(r))
    ok = np.isfinite(r) & (r > reading.range_min) & (r < reading.range_max)
    step = max(1, math.ceil(int(ok.sum()) / MAX_SCAN_POINTS))
    r, angles = r[ok][::step], angles[ok][::step]
    x, y, theta = oplus(pose, reading.mounting)
    c, s = np.cos(theta + angles), np.sin(theta + angles)
    return np.round(np.stack([x + r * c, y + r * s], axis=1), 3).tolist()


class LiveFeed:
    """What the replay tells the page: every answered pose, map and trajectory, published at a
    bounded rate (the newest wins)."""

    def __init__(self, view: LiveView, total: int, source: str):
        """`total`: readings to come (0 when unknown: live input)."""
        self.view, self.total, self.source = view, total, source
        self.start = time.monotonic()
        self.next_status = 0.0
        self.next_map = 0.0
        self.pending_map: MapReply | None = None
        self.step_times: list[list[float]] = []  # [sequence, compute, io, imbalance] per step
        self.last_step = -1

    def pose(self, sequence: int, step: int, pose: Pose, covariance, trace: dict,
             reading: LaserReading, counts: dict) -> None:
        if step > self.last_step:
            self.last_step = step
            self.step_times.append([sequence, trace.get("compute_max_ms", trace.get("total_ms", 0.0)),
                                    trace.get("io_ms", 0.0), trace.get("imbalance_ms", 0.0)])
            del self.step_times[:-200]
        now = time.monotonic()
        if now >= self.next_status or counts["answered"] == self.total:
            self.next_status = now + 1.0 / STATUS_HZ
            elapsed = now - self.start
            self.view.publish("status", {
                "source": self.source, "sequence": sequence, "step": step, "pose": list(pose),
                "ellipse": ellipse(covariance), "scan": scan_points(reading, pose),
                "total": self.total, **counts,
                "steps_per_s": round((self.last_step + 1) / elapsed, 2) if elapsed > 0 else 0.0,
                "step_ms": self.step_times})
        self.flush()

    def map(self, m: MapReply) -> None:
        self.pending_map = m
        self.flush()

    def trajectory(self, poses) -> None:
        self.view.publish("trajectory", {"poses": thin([[round(p[0], 3), round(p[1], 3)] for p in poses],
                                                        MAX_TRAJECTORY_POINTS)})

    def flush(self, force: bool = False) -> None:
        now = time.monotonic()
        if self.pending_map is not None and (force or now >= self.next_map):
            self.next_map = now + MAP_PERIOD_S
            self.view.publish("map", map_event(self.pending_map))
            self.pending_map = None

    def close(self) -> None:
        self.view.close()


def publish_outputs(view: LiveView, directory: Path) -> int:
    """Publishes a finished run's outputs (map.pgm + map.yaml, trajectory.tum, timings.csv) as
    the page's events; returns the number of readings."""
    directory = Path(directory)
    tum = directory / "trajectory.tum"
    if not tum.is_file():
        raise GatewayError(f"{directory}: no trajectory.tum (not a stormslam output folder?)")
    poses = [[float(v) for v in line.split()[1:3]] for line in tum.read_text().splitlines() if line.strip()]
    if (directory / "map.pgm").is_file() and (directory / "map.yaml").is_file():
        view.publish("map", _pgm_event(directory / "map.pgm", directory / "map.yaml"))
    view.publish("trajectory", {"poses": thin(poses, MAX_TRAJECTORY_POINTS)})
    rows = list(csv.DictReader(open(directory / "timings.csv"))) if (directory / "timings.csv").is_file() else []
    value = lambda row, *names: next((float(row[n]) for n in names if row.get(n)), 0.0)
    steps = [[int(r.get("reading") or i), value(r, "compute_max_ms", "total_ms"), value(r, "io_ms"),
              value(r, "imbalance_ms")] for i, r in enumerate(rows) if r.get("total_ms")]
    last = poses[-1] if poses else [0.0, 0.0]
    view.publish("status", {"source": str(directory), "sequence": len(poses) - 1, "step": len(steps),
                            "pose": [last[0], last[1], 0.0], "ellipse": [0.0, 0.0, 0.0], "scan": [],
                            "total": len(poses), "answered": len(rows), "dropped": len(poses) - len(rows),
                            "sent": len(poses), "malformed": 0, "steps_per_s": 0.0,
                            "step_ms": steps[-200:]})
    return len(poses)


def _pgm_event(pgm: Path, yaml: Path) -> dict:
    data = pgm.read_bytes()
    fields = data.split(maxsplit=4)  # P5, width, height, maxval, pixels
    if len(fields) < 5 or fields[0] != b"P5":
        raise GatewayError(f"{pgm}: not a binary PGM")
    width, height = int(fields[1]), int(fields[2])
    pixels = np.frombuffer(data[len(data) - width * height:], dtype=np.uint8).reshape(height, width)
    meta = dict(line.split(":", 1) for line in yaml.read_text().splitlines() if ":" in line)
    origin = [float(v) for v in meta["origin"].strip(" []").split(",")[:2]]
    return {"step": -1, "width": width, "height": height, "resolution": float(meta["resolution"]),
            "origin": origin, "png": base64.b64encode(encode_png(pixels, level=1)).decode()}
