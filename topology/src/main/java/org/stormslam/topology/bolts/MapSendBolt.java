package org.stormslam.topology.bolts;

import java.util.Map;
import org.apache.storm.Config;
import org.apache.storm.task.OutputCollector;
import org.apache.storm.task.TopologyContext;
import org.apache.storm.tuple.Tuple;
import org.apache.storm.utils.TupleUtils;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.TrajectoryReply;

/**
 * Returns each built map, then the corrected trajectory of the same step, to the gateway: the
 * map as the changes since the one the gateway last acknowledged ({@link MapAcknowledgements}).
 * A tick (1 s) takes acknowledgements that came in between and answers a request for a whole
 * map with the newest one.
 */
public final class MapSendBolt extends ReplySendBolt {

  private transient MapAcknowledgements acks;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    super.prepare(conf, context, out);
    acks = new MapAcknowledgements(settings(), new Counters(context, "mapsend", "acks",
        "bad_acks", "whole", "changes", "resent"));
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      MapReply again = acks.resend();
      if (again != null) {
        publish(again.session(), again);
      }
      return;
    }
    MapReply map = (MapReply) t.getValueByField("map");
    TrajectoryReply trajectory = (TrajectoryReply) t.getValueByField("trajectory");
    publish(map.session(), acks.next(map));
    publish(trajectory.session(), trajectory);
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void cleanup() {
    acks.close();
    super.cleanup();
  }
}
