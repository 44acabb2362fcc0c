"""ZooKeeper registration (kazoo): an ephemeral znode /stormslam/gateways/<session> whose JSON
data tells the topology's spout where the session's channels are (docs/gateway-protocol.md).

The registration outlives a ZooKeeper restart: kazoo reconnects on its own (bounded backoff), and
when the ZooKeeper session expired meanwhile — its ephemeral znode is then gone — the znode is
created again as soon as ZooKeeper is back. The topology keeps the session's particles while the
gateway is away for less than its end grace (`--session-grace`).

With digest credentials (zk_digest.py) the gateway authenticates, and the record and its parents
carry their ACL: anyone may read them, only a holder of the credentials may register, change or
delete a gateway. A parent that an earlier run without credentials left open is protected then;
one protected by other credentials is refused."""

import json
import logging
import threading
from datetime import datetime, timezone

from kazoo.client import KazooClient, KazooState
from kazoo.exceptions import NoAuthError, NodeExistsError
from kazoo.handlers.threading import KazooTimeoutError

from .errors import GatewayError
from .session import ZK_ROOT, znode
from .wire import VERSION
from .zk_digest import ENV, Digest

logging.getLogger("kazoo").setLevel(logging.CRITICAL)  # its retry chatter is not for users
log = logging.getLogger(__name__)


def record(session: str, broker_url: str, scan_queue: str, reply_queue: str, rate: str) -> dict:
    return {"session": session, "broker_url": broker_url, "scan_queue": scan_queue,
            "reply_queue": reply_queue, "wire_version": VERSION, "rate": rate,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds")}


# kazoo's timeout is also the ZooKeeper session's: a gateway (or a ZooKeeper) starved of CPU for a
# few seconds must not lose its ephemeral znode, which ends the session in the topology
SESSION_TIMEOUT = 30.0
RECONNECT_MAX_DELAY = 2.0  # seconds between kazoo's reconnection attempts, at most


class Registration:
    """Registers on construction; `close()` removes the znode and disconnects. With `take_over`
    (a gateway resuming its session) a znode left by the session's previous gateway, whose
    ZooKeeper session has not expired yet, is replaced. With `digest` the znodes carry its ACL."""

    def __init__(self, connect: str, data: dict, timeout: float = 5.0, take_over: bool = False,
                 session_timeout: float = SESSION_TIMEOUT, digest: Digest | None = None):
        self.path = znode(data["session"])
        self.data = json.dumps(data).encode()
        self.reregistered = 0  # znodes created again after an expired ZooKeeper session
        self._expired = threading.Event()
        self._registering = threading.Lock()
        self._acl = digest.acl() if digest else None  # None: kazoo's default, open to anyone
        self.zk = KazooClient(hosts=connect, timeout=session_timeout,
                              connection_retry={"max_tries": -1, "max_delay": RECONNECT_MAX_DELAY},
                              auth_data=digest.auth_data() if digest else None)
        try:
            self.zk.start(timeout=timeout)
        except KazooTimeoutError:
            self.zk.stop()
            self.zk.close()
            raise GatewayError(f"cannot reach ZooKeeper at {connect} within {timeout:g} s") from None
        try:
            if digest:
                self._protect_parents(digest)
            if take_over and self.zk.exists(self.path):
                self.zk.delete(self.path)
            self._create()
        except GatewayError:
            self.close()
            raise
        except NoAuthError:
            self.close()
            raise GatewayError(f"cannot register {self.path} in ZooKeeper at {connect}: {ZK_ROOT} is protected "
                               f"by a digest ACL" + ("" if digest else f": set {ENV} to its credentials")) from None
        except Exception as e:
            self.close()
            raise GatewayError(f"cannot register {self.path} in ZooKeeper at {connect}: {type(e).__name__}: {e}") from None
        self.zk.add_listener(self._on_state)

    def _create(self) -> None:
        self.zk.create(self.path, self.data, acl=self._acl, ephemeral=True, makepath=True)

    def _protect_parents(self, digest: Digest) -> None:
        """Every parent of the records carries the digest ACL: made so, or fixed when an earlier run
        without credentials left it open; one protected by other credentials is a GatewayError."""
        parts = ZK_ROOT.strip("/").split("/")
        for node in ("/" + "/".join(parts[:k]) for k in range(1, len(parts) + 1)):
            try:
                self.zk.create(node, acl=self._acl)
                continue
            except NodeExistsError:
                pass
            try:
                if digest.owns(self.zk.get_acls(node)[0]):
                    continue
                self.zk.set_acls(node, self._acl)
            except NoAuthError:
                raise GatewayError(f"{node} in ZooKeeper is protected by credentials other than {ENV}'s "
                                   f"(user {digest.user}): cannot register there") from None
            # its records made before now keep their own (open) ACL until their sessions end
            log.warning("%s in ZooKeeper was open to anyone (made by a run without credentials): it now "
                        "carries the digest ACL of user %s", node, digest.user)

    def _on_state(self, state) -> None:
        # kazoo's event thread: nothing blocking here
        if state == KazooState.LOST and not self._expired.is_set():
            self._expired.set()
            log.warning("the ZooKeeper session expired (ZooKeeper restarted or unreachable): %s is "
                        "gone; registering again when ZooKeeper is back", self.path)
        elif state == KazooState.CONNECTED and self._expired.is_set():
            self.zk.handler.spawn(self._register_again)

    def _register_again(self) -> None:
        # two CONNECTED events may spawn two attempts: the lock lets one of them register
        with self._registering:
            if not self._expired.is_set():
                return
            try:
                self._create()
            except NodeExistsError:
                pass  # this session's znode: created by an attempt whose answer was lost
            except Exception as e:  # ZooKeeper gone again: the next CONNECTED tries again
                log.warning("registering %s again failed: %s: %s", self.path, type(e).__name__, e)
                return
            self.reregistered += 1
            self._expired.clear()
        log.warning("registered %s again in ZooKeeper", self.path)

    def close(self) -> None:
        self.zk.remove_listener(self._on_state)
        try:
            if self.zk.connected and self.zk.exists(self.path):
                self.zk.delete(self.path)
        except Exception:
            pass  # the znode is ephemeral: it goes with the session anyway
        self.zk.stop()
        self.zk.close()
