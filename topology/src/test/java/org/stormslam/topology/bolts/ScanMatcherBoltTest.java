package org.stormslam.topology.bolts;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.List;
import java.util.concurrent.CompletableFuture;
import java.util.concurrent.TimeUnit;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.ids.Components;
import org.stormslam.topology.ids.Streams;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.step.ResamplerSession;
import org.stormslam.topology.step.StepEvents;
import org.stormslam.topology.step.TaskPartition;
import org.stormslam.topology.testing.BoltHarness;
import org.stormslam.topology.transport.ParticleTransports;

class ScanMatcherBoltTest {

  @Test
  void aReadingGivesTheTasksReportThenItsReadyOnceTheAssignmentCame() throws Exception {
    String session = "scanmatcher-test";
    ScanMatcherBolt bolt = new ScanMatcherBolt();
    // task 1 of 2: particles 3, 4, 5 of 6
    BoltHarness h = BoltHarness.prepare(bolt, Components.SCAN_MATCHER, 1,
        BoltTests.settings(session, 2), BoltTests.inMemory());
    LaserReading first = BoltTests.aces().get(0);
    ReadingMessage m = new ReadingMessage(session, 0, 0, first, first.odometry(),
        Pose2D.ZERO);
    var opener = ParticleTransports.opener(h.conf, "unused", -1);
    try (ResamplerSession resampler = ResamplerSession.open(session, 2, BoltTests.config(),
            opener, BoltTests.TIMEOUT, StepEvents.NONE, null);
        TaskPartition task0 = BoltTests.task(session, 0, h.conf)) {
      // execute blocks in the reassignment until the resampler broadcasts: run it aside
      CompletableFuture<Void> step = CompletableFuture.runAsync(
          () -> bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.READINGS, m)));
      assertTrue(h.collector.await(Streams.REPORTS, 1, 10_000), "the task reported");
      TaskStepReport report = h.collector.messages(Streams.REPORTS, TaskStepReport.class).get(0);
      assertEquals(1, report.taskId());
      assertEquals(List.of(3, 4, 5),
          report.values().stream().map(v -> v.index()).toList(), "the task's partition");
      assertTrue(h.collector.on(Streams.READY).isEmpty(), "not ready before the assignment");
      assertTrue(resampler.offer(report).isEmpty(), "task 0 has not reported");
      assertTrue(resampler.offer(task0.update(m)).isPresent(), "the step is decided");
      assertTrue(task0.migrate(0).completed());
      step.get(2 * BoltTests.TIMEOUT.toSeconds(), TimeUnit.SECONDS);
    }
    List<ReadyMessage> ready = h.collector.messages(Streams.READY, ReadyMessage.class);
    assertEquals(1, ready.size());
    assertEquals(0, ready.get(0).step());
    assertTrue(ready.get(0).completed(), "the step went as assigned");
    // the same reading again is stale: no second report
    bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.READINGS, m));
    assertEquals(1, h.collector.on(Streams.REPORTS).size());
    // once the session is over, its next step is not taken (the task left it)
    bolt.execute(h.tuple(Components.SPOUT, 0, Streams.ENDS, session));
    bolt.execute(h.tuple(Components.DISPATCHER, 0, Streams.READINGS,
        new ReadingMessage(session, 1, 5, first, first.odometry(), Pose2D.ZERO)));
    assertEquals(1, h.collector.on(Streams.REPORTS).size());
    bolt.cleanup();
  }
}
