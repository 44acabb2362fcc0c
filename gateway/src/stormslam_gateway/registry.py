"""ZooKeeper registration (kazoo): an ephemeral znode /stormslam/gateways/<session> whose JSON
data tells the topology's spout where the session's channels are (docs/gateway-protocol.md)."""

import json
import logging
from datetime import datetime, timezone

from kazoo.client import KazooClient
from kazoo.handlers.threading import KazooTimeoutError

from .errors import GatewayError
from .session import znode
from .wire import VERSION

logging.getLogger("kazoo").setLevel(logging.CRITICAL)  # its retry chatter is not for users


def record(session: str, broker_url: str, scan_queue: str, reply_queue: str, rate: str) -> dict:
    return {"session": session, "broker_url": broker_url, "scan_queue": scan_queue,
            "reply_queue": reply_queue, "wire_version": VERSION, "rate": rate,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds")}


# kazoo's timeout is also the ZooKeeper session's: a gateway (or a ZooKeeper) starved of CPU for a
# few seconds must not lose its ephemeral znode, which ends the session in the topology
SESSION_TIMEOUT = 30.0


class Registration:
    """Registers on construction; `close()` removes the znode and disconnects."""

    def __init__(self, connect: str, data: dict, timeout: float = 5.0):
        self.path = znode(data["session"])
        self.zk = KazooClient(hosts=connect, timeout=SESSION_TIMEOUT, connection_retry={"max_tries": 1})
        try:
            self.zk.start(timeout=timeout)
        except KazooTimeoutError:
            self.zk.stop()
            self.zk.close()
            raise GatewayError(f"cannot reach ZooKeeper at {connect} within {timeout:g} s") from None
        try:
            self.zk.create(self.path, json.dumps(data).encode(), ephemeral=True, makepath=True)
        except Exception as e:
            self.close()
            raise GatewayError(f"cannot register {self.path} in ZooKeeper at {connect}: {type(e).__name__}: {e}") from None

    def close(self) -> None:
        try:
            if self.zk.connected and self.zk.exists(self.path):
                self.zk.delete(self.path)
        except Exception:
            pass  # the znode is ephemeral: it goes with the session anyway
        self.zk.stop()
        self.zk.close()
