package org.stormslam.topology.bolts;

import org.apache.storm.tuple.Tuple;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.topology.ids.Streams;

/** Returns the best pose of every answered scan (with its timing trace) to the gateway. */
public final class BestParticleSendBolt extends ReplySendBolt {

  @Override
  public void execute(Tuple t) {
    PoseReply reply = (PoseReply) t.getValueByField(Streams.MESSAGE);
    publish(reply.session(), reply);
  }
}
