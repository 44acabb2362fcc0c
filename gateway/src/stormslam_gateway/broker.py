"""The AMQP side of replay (pika): declares the session's queues, publishes scan frames (and map
acknowledgements) with publisher confirms, and collects reply frames. Every wait is bounded."""

import logging
import ssl
import time
import urllib.parse

import pika
import pika.exceptions

from .errors import GatewayError

logging.getLogger("pika").setLevel(logging.CRITICAL)  # failures are reported as GatewayErrors


class BrokerLost(GatewayError):
    """The connection broke (the broker restarted or went away); `Broker.connect()` again."""


class BrokerUnreachable(GatewayError):
    """No connection could be made (refused, timed out): the broker may be restarting. Refused
    credentials or certificates, or a bad URL, are plain GatewayErrors: trying again won't help."""


def redact(url: str) -> str:
    """The URL without user name or password, for messages and the ZooKeeper record."""
    p = urllib.parse.urlsplit(url)
    host = p.hostname or "localhost"
    netloc = f"[{host}]" if ":" in host else host
    if p.port:
        netloc += f":{p.port}"
    return urllib.parse.urlunsplit((p.scheme, netloc, p.path, "", ""))


CA_PARAMETER = "cacertfile"  # RabbitMQ's URI query parameter for the CA that signed the broker


def parameters(url: str) -> pika.URLParameters:
    """pika's parameters for `url`. An amqps URL is TLS verifying the broker, chain and host name,
    against the CA file its query names (`?cacertfile=CA.pem`), else the system's CAs; its query
    names nothing else (pika would read other parameters as Python literals)."""
    split = urllib.parse.urlsplit(url)
    ca_file = None
    for key, value in urllib.parse.parse_qsl(split.query, keep_blank_values=True):
        if key != CA_PARAMETER:
            raise GatewayError(f"bad broker URL {redact(url)}: its query may only name a {CA_PARAMETER}=FILE,"
                               f" not {key}")
        ca_file = value
    tls = split.scheme == "amqps"
    if ca_file is not None and not tls:
        raise GatewayError(f"bad broker URL {redact(url)}: a {CA_PARAMETER} is for an amqps:// URL (TLS)")
    try:
        params = pika.URLParameters(urllib.parse.urlunsplit(split._replace(query="")))
    except Exception as e:
        raise GatewayError(f"bad broker URL {redact(url)}: {e}") from None
    if tls:
        try:
            context = ssl.create_default_context(cafile=ca_file)
        except (OSError, ssl.SSLError) as e:
            raise GatewayError(f"cannot use the broker's CA file {ca_file}: {e}") from None
        params.ssl_options = pika.SSLOptions(context, server_hostname=params.host)
    return params


class Broker:
    """One blocking connection: publish to the scan queue (and the map acknowledgement queue, when
    given), consume the reply queue. A broken connection raises `BrokerLost`; `connect()` makes a
    new one and declares the queues again (a restarted broker has lost them)."""

    def __init__(self, url: str, scan_queue: str, reply_queue: str, timeout: float = 5.0,
                 ack_queue: str | None = None):
        self.url = url
        self.scan_queue, self.reply_queue, self.ack_queue = scan_queue, reply_queue, ack_queue
        self.queues = [q for q in (scan_queue, reply_queue, ack_queue) if q]
        self.replies: list[tuple[float, bytes]] = []  # (time.monotonic() on arrival, frame)
        self.params = parameters(url)
        self.params.socket_timeout = timeout
        self.params.stack_timeout = timeout
        self.params.blocked_connection_timeout = max(30.0, timeout)
        self.params.connection_attempts = 1
        self.params.heartbeat = 30
        self.conn = self.channel = None
        self.connect()

    def connect(self) -> None:
        """(Re)connects and declares the session's queues; a GatewayError when it cannot."""
        self._drop_connection()
        try:
            self.conn = pika.BlockingConnection(self.params)
            self.channel = self.conn.channel()
            self.confirms = _confirm_delivery(self.channel, self.url)
            for q in self.queues:
                self.channel.queue_declare(q, durable=False, auto_delete=False)
            self.channel.basic_consume(self.reply_queue, self._on_reply, auto_ack=True)
        except pika.exceptions.ProbableAuthenticationError:
            raise GatewayError(f"the broker at {redact(self.url)} refused the credentials") from None
        except (pika.exceptions.AMQPError, OSError) as e:
            tls = _tls_failure(e)
            if tls is not None:
                raise GatewayError(f"TLS to the broker at {redact(self.url)} failed (is its certificate"
                                   f" signed by the CA the URL's {CA_PARAMETER} names, for that host?):"
                                   f" {tls}") from None
            raise BrokerUnreachable(f"cannot reach the broker at {redact(self.url)}: {_describe(e)}") from None

    def _drop_connection(self) -> None:
        if self.conn is not None and self.conn.is_open:
            try:
                self.conn.close()
            except (pika.exceptions.AMQPError, OSError):
                pass  # a broken connection: nothing to close politely
        self.conn = self.channel = None

    def _on_reply(self, _channel, _method, _props, body: bytes) -> None:
        self.replies.append((time.monotonic(), body))

    def publish(self, frame: bytes, sequence: int) -> None:
        try:
            self.channel.basic_publish(
                "", self.scan_queue, frame, mandatory=True,
                properties=pika.BasicProperties(content_type="application/x-stormslam-wire",
                                                type="scan", message_id=str(sequence)))
        except (pika.exceptions.AMQPError, OSError) as e:
            raise BrokerLost(f"publishing scan {sequence} failed: {_describe(e)}") from None

    def publish_ack(self, frame: bytes) -> None:
        try:
            self.channel.basic_publish("", self.ack_queue, frame, mandatory=True,
                                       properties=pika.BasicProperties(
                                           content_type="application/x-stormslam-wire", type="map_ack"))
        except (pika.exceptions.AMQPError, OSError) as e:
            raise BrokerLost(f"publishing a map acknowledgement failed: {_describe(e)}") from None

    def poll(self, seconds: float) -> list[tuple[float, bytes]]:
        """Waits up to `seconds` for replies (returns early when some arrived); takes them, each
        with its arrival time."""
        try:
            if not self.replies:
                self.conn.process_data_events(time_limit=max(0.0, seconds))
            else:
                self.conn.process_data_events(time_limit=0)
        except (pika.exceptions.AMQPError, OSError) as e:
            raise BrokerLost(f"lost the broker connection: {_describe(e)}") from None
        got, self.replies = self.replies, []
        return got

    def close(self, delete_queues: bool = True) -> None:
        if self.conn is None:
            return
        try:
            if delete_queues and self.channel.is_open:
                for q in self.queues:
                    self.channel.queue_delete(q)
            if self.conn.is_open:
                self.conn.close()
        except (pika.exceptions.AMQPError, OSError):
            pass  # closing after a failure: nothing more to do


def _confirm_delivery(channel, url: str) -> bool:
    """Publisher confirms where the broker advertises them. Qpid Broker-J (the embedded default)
    implements confirms but does not advertise the capability, which pika requires; there the
    gateway relies on the reply window, which acknowledges every scan end to end anyway."""
    try:
        channel.confirm_delivery()
        return True
    except pika.exceptions.MethodNotImplemented:
        logging.getLogger(__name__).info(
            "the broker at %s does not advertise publisher confirms: scans are acknowledged by"
            " the replies only", redact(url))
        return False


def _tls_failure(e: BaseException) -> str | None:
    """The TLS error under a connection failure, if that is what it was."""
    seen = set()
    while e is not None and id(e) not in seen:
        seen.add(id(e))
        if isinstance(e, ssl.SSLError):
            return str(e)
        e = getattr(e, "exception", None) or (e.args[0] if e.args and isinstance(e.args[0], BaseException)
                                                  else None) or e.__cause__ or e.__context__
    return None


def _describe(e: Exception) -> str:
    text = str(e) or repr(e)
    if isinstance(e, pika.exceptions.AMQPConnectionError) and e.args:
        inner = e.args[0]
        text = str(getattr(inner, "exception", inner)) or type(inner).__name__
    return f"{type(e).__name__}: {text}"
