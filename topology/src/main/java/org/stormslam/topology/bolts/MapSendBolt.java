package org.stormslam.topology.bolts;

import org.apache.storm.tuple.Tuple;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.TrajectoryReply;

/** Returns each built map, then the corrected trajectory of the same step, to the gateway. */
public final class MapSendBolt extends ReplySendBolt {

  @Override
  public void execute(Tuple t) {
    MapReply map = (MapReply) t.getValueByField("map");
    TrajectoryReply trajectory = (TrajectoryReply) t.getValueByField("trajectory");
    publish(map.session(), map);
    publish(trajectory.session(), trajectory);
  }
}
