package org.stormslam.topology.bolts;

import java.util.Map;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.topology.OutputFieldsDeclarer;
import org.apache.storm.topology.base.BaseRichBolt;
import org.slf4j.Logger;
import org.slf4j.LoggerFactory;
import org.stormslam.core.wire.WireCodec;
import org.stormslam.core.wire.WireMessage;
import org.stormslam.topology.broker.ReplyPublisher;
import org.stormslam.topology.broker.TransportException;
import org.stormslam.topology.settings.TopologySettings;

/**
 * What the two send bolts share: publishing wire replies on the reply queue of the session they
 * belong to (a publisher per session, replaced when the session changes). A reply that cannot
 * be delivered is counted and logged; the topology goes on.
 */
abstract class ReplySendBolt extends BaseRichBolt {

  private static final Logger LOG = LoggerFactory.getLogger(ReplySendBolt.class);

  private transient TopologySettings settings;
  private transient Counters counters;
  private transient String session;
  private transient ReplyPublisher publisher;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    this.settings = TopologySettings.fromStormConf(conf);
    this.counters = new Counters(context, context.getThisComponentId(), "sent", "failed");
  }

  final TopologySettings settings() {
    return settings;
  }

  final void publish(String sessionId, WireMessage reply) {
    try {
      if (publisher == null || !sessionId.equals(session)) {
        close();
        publisher = ReplyPublisher.open(settings.amqpUrl(), sessionId, settings.stepTimeout());
        session = sessionId;
      }
      publisher.publish(WireCodec.encode(reply));
      counters.inc("sent");
    } catch (TransportException e) {
      counters.inc("failed");
      LOG.warn("session {}: {} not delivered: {}", sessionId,
          reply.getClass().getSimpleName(), e.getMessage());
      close();
    }
  }

  private void close() {
    if (publisher != null) {
      publisher.close();
      publisher = null;
    }
  }

  @Override
  public void cleanup() {
    close();
  }

  @Override
  public void declareOutputFields(OutputFieldsDeclarer d) {
    // the replies leave the topology through the broker
  }
}
