package org.stormslam.topology.bolts;

import java.time.Duration;
import java.util.List;
import java.util.Map;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.topology.settings.TopologySettings;
import org.stormslam.topology.step.StepEvents;
import org.stormslam.topology.step.TaskPartition;
import org.stormslam.topology.transport.ParticleTransports;

/** What the bolt unit tests share: a small configuration and the in-memory transport. */
final class BoltTests {

  static final Duration TIMEOUT = Duration.ofSeconds(5);

  private BoltTests() {}

  static SlamConfig config() {
    return SlamConfig.defaults().with(Parameter.particles, 6).with(Parameter.seed, 3);
  }

  static TopologySettings settings(String session, int scanMatchers) {
    // the broker URL is never used: the particle transport is in memory, and these bolts do
    // not talk to the gateway
    return new TopologySettings("amqp://127.0.0.1:9/%2F", null, session, scanMatchers, config(),
        TIMEOUT);
  }

  static Map<String, Object> inMemory() {
    return Map.of(ParticleTransports.KEY_TRANSPORT, "memory");
  }

  /** ScanMatcher task {@code t} of 2 outside Storm, on the transport of {@code conf}. */
  static TaskPartition task(String session, int t, Map<String, Object> conf) throws Exception {
    return TaskPartition.open(session, t, 2, config(),
        new ParticleUpdater(config(), new PatchIds(t + 1)),
        ParticleTransports.opener(conf, "unused", t), TIMEOUT, StepEvents.NONE, null);
  }

  static List<LaserReading> aces() throws Exception {
    return LogReaders.read(TestData.shipped("aces_300.clf"));
  }
}
