package org.stormslam.topology.bolts;

import java.util.Map;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichBolt;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.utils.Utils;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireMessage;
import org.stormslam.topology.broker.BrokerOutages;
import org.stormslam.topology.broker.ReplyPublisher;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.settings.TopologySettings;

/**
 * What the two send bolts share: publishing wire replies on the reply queue of the session they
 * belong to (a publisher per session, replaced when the session changes). While the broker is
 * away (restarting) a reply waits for it, at most two step timeouts: the gateway's window holds
 * the scans it has not been answered, so a reply dropped here would stall the session. A reply
 * that cannot be delivered is counted and logged; the topology goes on.
 */
abstract class ReplySendBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ReplySendBolt.class);

  /** How often a reply waiting for the broker tries again. */
  private static final long BROKER_RETRY_MS = 250;

  private transient TopologySettings settings;
  private transient Counters counters;
  /** A publisher per session, to its reply queue. */
  private transient SessionStates<ReplyPublisher> publishers;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.settings = TopologySettings.fromStormConf(conf);
    this.counters = new Counters(context, context.getThisComponentId(), "sent", "failed");
    this.publishers = new SessionStates<>(conf, context.getThisComponentId(),
        ReplyPublisher::close);
    BrokerOutages.report(context);
  }

  /** The spout's word that a session is over: its publisher is closed. */
  final boolean ended(Tuple t) {
    if (!t.getSourceStreamId().equals(Streams.ENDS)) {
      return false;
    }
    end(t.getString(0));
    return true;
  }

  /** Frees what this bolt held for the session. */
  void end(String sessionId) {
    publishers.end(sessionId);
  }

  final TopologySettings settings() {
    return settings;
  }

  final void publish(String sessionId, WireMessage reply) {
    byte[] frame = WireCodec.encode(reply);
    long deadline = System.nanoTime() + 2 * settings.stepTimeout().toNanos();
    while (true) {
      ReplyPublisher publisher = publishers.get(sessionId);
      try {
        if (publisher == null) {
          publisher = ReplyPublisher.open(settings.amqpUrl(), sessionId, settings.stepTimeout());
          publishers.put(sessionId, publisher);
        }
        publisher.publish(frame);
        counters.inc("sent");
        return;
      } catch (TransportException e) {
        // connected: the broker refused it (the gateway's queue is gone); else it is away
        boolean brokerAway = publisher == null || !publisher.connected();
        if (!brokerAway || System.nanoTime() > deadline) {
          counters.inc("failed");
          LOG.warn("session {}: {} not delivered: {}", sessionId,
              reply.getClass().getSimpleName(), e.getMessage());
          publishers.end(sessionId);
          return;
        }
        Utils.sleep(BROKER_RETRY_MS);
      }
    }
  }

  @Override
  public void cleanup() {
    publishers.closeAll();
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    // the replies leave the topology through the broker
  }
}
