"""Session ids and the broker/ZooKeeper names derived from them (docs/gateway-protocol.md)."""

import re
import secrets
from datetime import datetime, timezone
from pathlib import Path

from .errors import GatewayError

_ALLOWED = re.compile(r"[A-Za-z0-9_-]{1,64}")
ZK_ROOT = "/stormslam/gateways"


def new_session(input_path: Path) -> str:
    """`<input stem>-<UTC start yyyymmddThhmmss>-<16 random hex digits>`: readable, unique, and
    not to be guessed (the queue names derive from it: a client of the broker that cannot read
    the registry cannot find another session's queues by trying names)."""
    stem = re.sub(r"[^A-Za-z0-9_-]", "_", input_path.stem or input_path.name)[:28] or "input"
    return f"{stem}-{datetime.now(timezone.utc):%Y%m%dT%H%M%S}-{secrets.token_hex(8)}"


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
