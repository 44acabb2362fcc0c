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

  private transient Counters counters;
  private transient SessionStates<MapAcknowledgements> acks;

  @Override
  public void prepare(Map<String, Object> conf, TopologyContext context, OutputCollector out) {
    super.prepare(conf, context, out);
    counters = new Counters(context, "mapsend", "acks", "bad_acks", "whole", "changes", "resent");
    acks = new SessionStates<>(conf, "mapsend", MapAcknowledgements::close);
  }

  @Override
  public void execute(Tuple t) {
    if (TupleUtils.isTick(t)) {
      for (MapAcknowledgements session : acks.all()) {
        MapReply again = session.resend();
        if (again != null) {
          publish(again.session(), again);
        }
      }
      return;
    }
    if (ended(t)) {
      return;
    }
    MapReply map = (MapReply) t.getValueByField("map");
    TrajectoryReply trajectory = (TrajectoryReply) t.getValueByField("trajectory");
    MapAcknowledgements session = acks.get(map.session());
    if (session == null) {
      session = new MapAcknowledgements(settings(), counters, map.session());
      acks.put(map.session(), session);
    }
    publish(map.session(), session.next(map));
    publish(trajectory.session(), trajectory);
  }

  @Override
  void end(String sessionId) {
    super.end(sessionId);
    acks.end(sessionId);
  }

  @Override
  public Map<String, Object> getComponentConfiguration() {
    return Map.of(Config.TOPOLOGY_TICK_TUPLE_FREQ_SECS, 1);
  }

  @Override
  public void cleanup() {
    acks.closeAll();
    super.cleanup();
  }
}
