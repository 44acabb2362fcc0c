"""Session ids and the broker/ZooKeeper names derived from them (docs/gateway-protocol.md)."""

import itertools
import os
import re
from datetime import datetime, timezone
from pathlib import Path

from .errors import GatewayError

_ALLOWED = re.compile(r"[A-Za-z0-9_-]{1,64}")
ZK_ROOT = "/stormslam/gateways"
_CALLS = itertools.count()


def new_session(input_path: Path) -> str:
    """`<input stem>-<UTC start yyyymmddThhmmss>-<pid>`, plus `-<n>` for the n-th further
    session of the same process: readable, and unique per run on a host."""
    stem = re.sub(r"[^A-Za-z0-9_-]", "_", input_path.stem or input_path.name)[:32] or "input"
    n = next(_CALLS)
    return f"{stem}-{datetime.now(timezone.utc):%Y%m%dT%H%M%S}-{os.getpid()}" + (f"-{n}" if n else "")


def check_session(session: str) -> str:
    if not _ALLOWED.fullmatch(session):
        raise GatewayError(f"session id {session!r}: use 1-64 of A-Z a-z 0-9 _ -")
    return session


def scan_queue(session: str) -> str:
    return f"stormslam.{session}.scans"


def reply_queue(session: str) -> str:
    return f"stormslam.{session}.replies"


def ack_queue(session: str) -> str:
    return f"stormslam.{session}.acks"


def znode(session: str) -> str:
    return f"{ZK_ROOT}/{session}"
