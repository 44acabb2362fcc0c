package org.stormslam.topology;

import java.util.List;
import org.apache.storm.Config;
import org.apache.storm.generated.StormTopology;
import org.apache.storm.topology.TopologyBuilder;
import org.stormslam.topology.bolts.BestParticleSendBolt;
import org.stormslam.topology.bolts.DispatcherBolt;
import org.stormslam.topology.bolts.MapBuildingBolt;
import org.stormslam.topology.bolts.MapSendBolt;
import org.stormslam.topology.bolts.ResamplingBolt;
import org.stormslam.topology.bolts.ScanMatcherBolt;
import org.stormslam.topology.idle.DoorbellHook;
import org.stormslam.topology.idle.DoorbellWait;
import org.stormslam.topology.idle.RingingTupleSerializer;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.kryo.SlamKryo;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.spout.LaserScanSpout;

/**
 * The paper's workflow as a Storm topology:
 *
 * <pre>
 * LaserScanSpout → DispatcherBolt ⇉ ScanMatcherBolt ×p → ResamplingBolt
 *                     ↑   ready ─────────┘   ↑ RabbitMQ: assignment, values, maps ↓
 *                     └──────── step outcome ─────────────────────────┘
 * DispatcherBolt → BestParticleSendBolt → gateway      (pose replies)
 * Dispatcher + ResamplingBolt → MapBuildingBolt → MapSendBolt → gateway   (maps, trajectory)
 * </pre>
 *
 * Every bolt keeps a state per session ({@code bolts.SessionStates}): the
 * spout serves several sessions at once, and its word that one is over reaches them all.
 *
 * The dispatcher/ScanMatcher/resampler loop is a cycle: Storm runs it, and no tuple is
 * anchored, so Storm's acker never tracks it; the step protocol (session, step, timeouts)
 * replaces Storm's replay.
 */
public final class SlamTopology {

  private SlamTopology() {}

  public static StormTopology build(TopologySettings settings) {
    TopologyBuilder b = new TopologyBuilder();
    b.setSpout(Components.SPOUT, new LaserScanSpout(), 1);
    b.setBolt(Components.DISPATCHER, new DispatcherBolt(), 1)
        .globalGrouping(Components.SPOUT)
        .globalGrouping(Components.SPOUT, Streams.ENDS)
        .globalGrouping(Components.SCAN_MATCHER, Streams.READY)
        .globalGrouping(Components.RESAMPLER, Streams.OUTCOMES)
        .globalGrouping(Components.RESAMPLER, Streams.REWINDS)
        .globalGrouping(Components.SCAN_MATCHER, Streams.REJOINS)
        .globalGrouping(Components.MAP_BUILDER, Streams.REJOINS);
    b.setBolt(Components.SCAN_MATCHER, new ScanMatcherBolt(), settings.scanMatchers())
        .allGrouping(Components.DISPATCHER, Streams.READINGS)
        .allGrouping(Components.SPOUT, Streams.ENDS)
        .allGrouping(Components.DISPATCHER, Streams.REWINDS);
    b.setBolt(Components.RESAMPLER, new ResamplingBolt(), 1)
        .globalGrouping(Components.SCAN_MATCHER, Streams.REPORTS)
        .globalGrouping(Components.SPOUT, Streams.ENDS)
        .globalGrouping(Components.SCAN_MATCHER, Streams.REWINDS);
    b.setBolt(Components.MAP_BUILDER, new MapBuildingBolt(), 1)
        .globalGrouping(Components.DISPATCHER, Streams.READINGS)
        .globalGrouping(Components.DISPATCHER, Streams.ODOMETRY)
        .globalGrouping(Components.RESAMPLER, Streams.PATHS)
        .globalGrouping(Components.SPOUT, Streams.ENDS);
    b.setBolt(Components.BEST_PARTICLE_SEND, new BestParticleSendBolt(), 1)
        .globalGrouping(Components.DISPATCHER, Streams.POSES)
        .globalGrouping(Components.SPOUT, Streams.ENDS);
    b.setBolt(Components.MAP_SEND, new MapSendBolt(), 1)
        .globalGrouping(Components.MAP_BUILDER, Streams.MAPS)
        .globalGrouping(Components.SPOUT, Streams.ENDS);
    return b.createTopology();
  }

  /**
   * The Storm configuration of the topology: the settings, Kryo with our serializers for every
   * type that travels in a tuple, registration required and no Java-serialization fallback.
   */
  public static Config config(TopologySettings settings) {
    Config conf = new Config();
    conf.putAll(settings.toStormConf());
    for (SlamKryo.Registration r : SlamKryo.REGISTRATIONS) {
      conf.registerSerialization(r.type(), r.serializer());
    }
    conf.setFallBackOnJavaSerialization(false);
    conf.setSkipMissingKryoRegistrations(false);
    // no acking: the gateway's window (lossless) or the dispatcher's dropping (real time)
    // bounds what is in flight, and the step protocol replaces Storm's replay
    conf.setNumAckers(0);
    conf.setNumWorkers(1);
    // Each step leaves most bolts idle for a whole scan match, and on a small machine their
    // wake-ups take CPU from the ScanMatchers: a bolt only waits on a doorbell, rung by the hook
    // when a task of its worker sends it a tuple, and by the tuple serializer when one comes
    // from another worker (DoorbellWait; the spout's is rung by its broker consumer). Before its
    // first tuple a bolt parks for ~5 ms (100 × parkNanos) after each look, not for Storm's
    // default ~50 ms (1000 ×), before Storm's 1 ms sleeps.
    conf.put(Config.TOPOLOGY_BOLT_WAIT_PROGRESSIVE_LEVEL2_COUNT, 100);
    conf.put(Config.TOPOLOGY_BOLT_WAIT_STRATEGY, DoorbellWait.class.getName());
    conf.put(Config.TOPOLOGY_SPOUT_WAIT_STRATEGY, DoorbellWait.class.getName());
    conf.put(Config.TOPOLOGY_AUTO_TASK_HOOKS, List.of(DoorbellHook.class.getName()));
    conf.put(Config.TOPOLOGY_TUPLE_SERIALIZER, RingingTupleSerializer.class.getName());
    return conf;
  }
}
