package org.stormslam.topology.bolts;

import java.util.ArrayList;
import java.util.List;
import java.util.concurrent.BlockingQueue;
import java.util.concurrent.LinkedBlockingQueue;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.wire.MapAck;
import org.stormslam.core.wire.MapChanges;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.MapStream;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireFormatException;
import org.stormslam.core.wire.WireMessage;
import org.stormslam.topology.broker.QueueSource;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.settings.TopologySettings;

/**
 * The map send bolt's state of one session: the {@link MapStream} that decides between a whole
 * map and the changes, fed by the gateway's acknowledgements ({@link QueueSource#acks}; the
 * broker's thread only queues them, this class reads them on the executor). A bad acknowledgement is counted
 * and logged, and changes nothing.
 */
final class MapAcknowledgements implements AutoCloseable {

  private static final Logger LOG = LoggerFactory.getLogger(MapAcknowledgements.class);

  private static final long REOPEN_NANOS = 2_000_000_000L;

  private final TopologySettings settings;
  private final Counters counters;
  private final BlockingQueue<byte[]> inbox = new LinkedBlockingQueue<>(1024);
  private final String session;
  private final MapStream stream;
  private QueueSource source;
  /** When a source the broker closed (a restart) is tried again next. */
  private long reopenAt;

  /** Consumes the session's acknowledgements (when its gateway sends any). */
  MapAcknowledgements(TopologySettings settings, Counters counters, String session) {
    this.settings = settings;
    this.counters = counters;
    this.session = session;
    this.stream = new MapStream(session);
    try {
      source = QueueSource.acks(settings.amqpUrl(), session, settings.stepTimeout(), inbox);
    } catch (TransportException e) {
      LOG.warn("session {}: no map acknowledgements, maps go whole: {}", session, e.getMessage());
    }
    if (source == null) {
      LOG.info("session {}: the gateway acknowledges no maps; every map goes whole", session);
    }
  }

  /** What to send for a newly built map of the session. */
  WireMessage next(MapReply map) {
    drain();
    WireMessage out = stream.next(map);
    counters.inc(out instanceof MapChanges ? "changes" : "whole");
    return out;
  }

  /** The newest map, whole, if the gateway asked for it since; else null. */
  MapReply resend() {
    drain();
    MapReply again = stream.resend();
    if (again != null) {
      counters.inc("resent");
    }
    return again;
  }

  /**
   * After a broker restart the acknowledgement queue is gone until the gateway declares it
   * again: consume it again once it is there (until then the maps go as changes on the newest
   * map acknowledged before, or whole when the gateway asks and it gets through).
   */
  private void reopenIfLost() {
    if (source == null || source.isOpen() || System.nanoTime() < reopenAt) {
      return;
    }
    reopenAt = System.nanoTime() + REOPEN_NANOS;
    try {
      QueueSource again = QueueSource.acks(settings.amqpUrl(), session, settings.stepTimeout(),
          inbox);
      if (again != null) {
        source.close();
        source = again;
        LOG.info("session {}: consuming the map acknowledgements again", session);
      }
    } catch (TransportException e) {
      // the broker is still away: next time
    }
  }

  private void drain() {
    reopenIfLost();
    List<byte[]> frames = new ArrayList<>();
    inbox.drainTo(frames);
    for (byte[] frame : frames) {
      try {
        WireMessage m = WireCodec.decode(frame);
        if (m instanceof MapAck ack && ack.session().equals(session) && stream.acknowledge(ack)) {
          counters.inc("acks");
        } else {
          counters.inc("bad_acks");
          LOG.debug("session {}: ignored {}", session, m);
        }
      } catch (WireFormatException e) {
        counters.inc("bad_acks");
        LOG.warn("session {}: refused a map acknowledgement: {}", session, e.getMessage());
      }
    }
  }

  @Override
  public void close() {
    if (source != null) {
      source.close();
      source = null;
    }
  }
}
