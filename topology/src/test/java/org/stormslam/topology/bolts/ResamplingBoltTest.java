package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.step.TaskPartition;
import org.stormslam.topology.testing.BoltHarness;
import org.stormslam.topology.transport.InMemoryParticleTransport;

class ResamplingBoltTest {

  @Test
  void everyTasksReportGivesOneOutcomeAndOneBestPath() throws Exception {
    String session = "resample-test";
    ResamplingBolt bolt = new ResamplingBolt();
    BoltHarness h = BoltHarness.prepare(bolt, Components.RESAMPLER, 0,
        BoltTests.settings(session, 2), BoltTests.inMemory());
    LaserReading first = BoltTests.aces().get(0);
    ReadingMessage m = new ReadingMessage(session, 0, 0, first, first.odometry(),
        Pose2D.ZERO);
    try (TaskPartition t0 = BoltTests.task(session, 0, h.conf);
        TaskPartition t1 = BoltTests.task(session, 1, h.conf)) {
      TaskStepReport r0 = t0.update(m);
      TaskStepReport r1 = t1.update(m);
      bolt.execute(h.tuple(Components.SCAN_MATCHER, 0, Streams.REPORTS, r0));
      assertTrue(h.collector.on(Streams.OUTCOMES).isEmpty(), "task 1 has not reported");
      bolt.execute(h.tuple(Components.SCAN_MATCHER, 1, Streams.REPORTS, r1));
      bolt.execute(h.tuple(Components.SCAN_MATCHER, 1, Streams.REPORTS, r1));
    }
    List<StepOutcome> outcomes = h.collector.messages(Streams.OUTCOMES, StepOutcome.class);
    assertEquals(1, outcomes.size(), "one outcome; the repeated report is stale");
    assertEquals(0, outcomes.get(0).step());
    assertEquals(2, outcomes.get(0).liveTasks().length);
    List<BestPathMessage> paths = h.collector.messages(Streams.PATHS, BestPathMessage.class);
    assertEquals(1, paths.size());
    assertEquals(1, paths.get(0).readingIndices().length, "the path of step 0 is one node");
    assertTrue(InMemoryParticleTransport.exists(session));
    // the gateway is gone: the session's queues go with it
    bolt.execute(h.tuple(Components.SPOUT, 0, Streams.ENDS, session));
    assertFalse(InMemoryParticleTransport.exists(session), "the session's queues are deleted");
    bolt.cleanup();
  }

  @Test
  void aReportOfAnUnknownSessionMidRunIsStale() throws Exception {
    ResamplingBolt bolt = new ResamplingBolt();
    BoltHarness h = BoltHarness.prepare(bolt, Components.RESAMPLER, 0,
        BoltTests.settings("resample-stale", 2), BoltTests.inMemory());
    // a session is only started by its first step's reports
    bolt.execute(h.tuple(Components.SCAN_MATCHER, 0, Streams.REPORTS,
        new TaskStepReport("resample-stale", 3, 0, List.of(), List.of(), 0, 0, 0, 0, 0)));
    bolt.execute(h.tick());
    assertTrue(h.collector.on(Streams.OUTCOMES).isEmpty());
    assertTrue(h.collector.on(Streams.PATHS).isEmpty());
    assertTrue(h.collector.errors.isEmpty());
  }
}
