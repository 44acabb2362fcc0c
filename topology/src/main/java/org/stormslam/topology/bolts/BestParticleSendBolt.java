package org.stormslam.topology.bolts;

import org.apache.storm.tuple.Tuple;
import org.stormslam.core.wire.WireMessage;
import org.stormslam.topology.ids.Streams;

/**
 * Returns the best pose of every answered scan (with its timing trace) to the gateway, and the
 * refusal of every scan that broke a per-session limit.
 */
public final class BestParticleSendBolt extends ReplySendBolt {

  @Override
  public void execute(Tuple t) {
    if (ended(t)) {
      return;
    }
    WireMessage reply = (WireMessage) t.getValueByField(Streams.MESSAGE);
    publish(reply.session(), reply);
  }
}
