package org.stormslam.topology.step;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.nio.file.Path;
import java.time.Duration;
import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import java.util.concurrent.ConcurrentHashMap;
import java.util.concurrent.ExecutorService;
import java.util.concurrent.Executors;
import java.util.concurrent.Future;
import java.util.concurrent.atomic.AtomicLong;
import org.junit.jupiter.api.AfterAll;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.CsvSource;
import org.junit.jupiter.params.provider.ValueSource;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.Particle;
import org.stormslam.core.filter.ParticleUpdater;
import org.stormslam.core.filter.SlamProcessor.StepResult;
import org.stormslam.core.filter.SlamProcessor;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.ScanFrame;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.topology.checkpoint.Checkpoints;
import org.stormslam.topology.checkpoint.RedisCheckpointStore;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.TaskStepReport;
import org.stormslam.topology.testing.LocalRedis;
import org.stormslam.topology.testing.TestConfigs;
import org.stormslam.topology.transport.FaultInjectingTransport;
import org.stormslam.topology.transport.FaultPlan;
import org.stormslam.topology.transport.InMemoryParticleTransport;
import org.stormslam.topology.transport.ParticleTransport;

/**
 * The step protocol without Storm or a broker: a dispatcher, a resampler and p ScanMatcher
 * tasks (each on its own thread, as in the topology) over the in-memory transport give the
 * serial core's answers bit for bit — and still do when the transport duplicates, delays and
 * reorders the reassignment messages.
 */
class StepProtocolEqualsSerialTest {

  private static final Duration TIMEOUT = Duration.ofSeconds(20);
  private static final ExecutorService TASK_THREADS = Executors.newFixedThreadPool(4);
  private static final AtomicLong SESSIONS = new AtomicLong();

  @AfterAll
  static void stopThreads() {
    TASK_THREADS.shutdownNow();
  }

  /** No task goes silent. */
  private static final int NONE = -1;

  @ParameterizedTest(name = "ACES excerpt, p = {0}")
  @ValueSource(ints = {1, 2, 3, 4})
  void theProtocolOverTheInMemoryTransportEqualsSerial(int p) throws Exception {
    Run run = run(p, null, null, NONE, 0);
    run.assertEqualsSerial();
  }

  @ParameterizedTest(name = "task 2 of 3 silent from step {0}")
  @ValueSource(ints = {3, 8, 19})
  void aTaskThatFallsSilentCostsARewindNotTheResult(int silentFrom) throws Exception {
    // checkpoints after steps 4, 9, 14, …: silent from step 3, the run starts over; from 8,
    // it goes back to 4; from 19, to 14
    Checkpoints checkpoints = Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    Run run = run(3, null, checkpoints, 2, silentFrom);
    run.assertEqualsSerial();
    assertEquals(2L, run.counted.get("rewinds"),
        "one rewind, counted by the resampler and by the dispatcher: " + run.counted);
    assertEquals(silentFrom < 5 ? null : 2L, run.counted.get("restored"),
        "the two live tasks restored their share from the checkpoint");
  }

  @ParameterizedTest(name = "{0} restarted at step {1}")
  @CsvSource({"scanmatcher-1, 12", "resampler, 13", "dispatcher, 17", "dispatcher, 3"})
  void aParticipantThatLosesItsStateCostsARewindNotTheResult(String who, long atStep)
      throws Exception {
    // as when its worker JVM is killed and restarted: checkpoints after steps 4, 9, 14, …; a
    // restarted task is given up, asks to rejoin and is taken in at the next checkpoint; a
    // restarted resampler leaves the step past its deadline, and every task goes back; a
    // restarted dispatcher resumes from the store and sends every task back
    Checkpoints checkpoints = Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    Run run = run(3, null, checkpoints, NONE, 0, Duration.ofMillis(700),
        new Restart(who, atStep));
    run.assertEqualsSerial();
    for (int t = 0; t < 3; t++) {
      assertTrue(run.tasks.get(t) != null && run.tasks.get(t).isLive(),
          "task " + t + " takes part again at the end");
    }
    assertTrue(run.counted.getOrDefault("rewinds", 0L) > 0, "rewinds: " + run.counted);
    assertTrue(run.answers.values().stream().anyMatch(r -> r.timings().stream()
        .anyMatch(t -> t.name().equals("recovery_ms"))), "the first new step says how long the"
        + " recovery took");
    switch (who) {
      case "dispatcher" -> assertEquals(1L, run.counted.get("resumed"), "resumed once");
      case "scanmatcher-1" -> assertEquals(1L, run.counted.get("rejoins"), "taken in once");
      default -> assertEquals(null, run.counted.get("abandoned"), "no step abandoned");
    }
  }

  @ParameterizedTest(name = "{0}, {1} restarted")
  @CsvSource({"offset100, nobody", "offset100, dispatcher", "dropout2, dispatcher",
      "slip50, dispatcher"})
  void whatTheDispatcherDoesForBadOdometryIsTheSerialCoresToo(String fixture, String who)
      throws Exception {
    // offset100: odometry 100 ms ahead of the scans, paired back (odometryTimeOffset); dropout2:
    // the odometry frozen for 2 s now and then, readings taken in by the gate all the same
    // (frozenUpdate); slip50: half of each turn in place unreported, turns counted as far as
    // the steps' best poses turned (matchedTurnUpdate). The dispatcher pairs and gates every
    // scan it takes, and again from its snapshot after a rewind or a restart; the serial core
    // does it once.
    Path log = TestData.repoRoot().resolve("testdata/degraded/aces_300_" + fixture + ".clf");
    boolean offset = fixture.equals("offset100");
    SlamConfig handled = offset
        ? TestConfigs.acesExcerpt().with(Parameter.odometryTimeOffset, 0.1)
        : TestConfigs.acesExcerpt();
    SlamConfig without = switch (fixture) {
      case "offset100" -> TestConfigs.acesExcerpt();
      case "dropout2" -> TestConfigs.acesExcerpt().with(Parameter.frozenUpdate, 0);
      default -> TestConfigs.acesExcerpt().with(Parameter.matchedTurnUpdate, 0);
    };
    Checkpoints checkpoints = Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 5));
    Run run = run(2, null, checkpoints, NONE, 0, Duration.ofMillis(700),
        who.equals("nobody") ? null : new Restart(who, 17), handled, log);
    run.assertEqualsSerial();
    assertNotEquals(new Run(run.readings, without).bestPoses(), run.bestPoses(),
        "handling the odometry changes the result on this log");
  }

  @Test
  void lostReassignmentMessagesCostARewindNotTheResult() throws Exception {
    // with checkpoints, a step whose reassignment lost a message (a task kept or substituted
    // particles) is done again from the last checkpoint
    Checkpoints checkpoints = Checkpoints.fromStormConf(
        Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 4));
    FaultPlan plan = FaultPlan.parse("seed=11,drop=0.08");
    Run run = run(3, plan, checkpoints, NONE, 0, Duration.ofMillis(700));
    run.assertEqualsSerial();
    assertTrue(run.faults()[0] > 0, "messages were dropped");
    assertTrue(run.counted.getOrDefault("rewinds", 0L) > 0, "rewinds: " + run.counted);
  }

  @Test
  void aCheckpointStoreThatFailsCostsTheCheckpointsNotTheRun() throws Exception {
    // a Redis store where nothing listens: every part fails, so no checkpoint is complete
    Checkpoints checkpoints = Checkpoints.of(RedisCheckpointStore.of(
        "redis://127.0.0.1:" + LocalRedis.deadPort() + "/0", Duration.ofSeconds(1)), 5);
    Run run = run(3, null, checkpoints, NONE, 0);
    run.assertEqualsSerial();
    assertTrue(run.counted.getOrDefault("checkpoint_errors", 0L) >= 3 * 5,
        "each task, the resampler and the dispatcher counted each checkpoint: " + run.counted);
    assertTrue(run.answers.values().stream().flatMap(a -> a.timings().stream())
        .noneMatch(t -> t.name().equals("checkpoint_bytes")), "no checkpoint completed");
  }

  @Test
  void aTaskLostWhileTheCheckpointStoreFailsHasItsParticlesDropped() throws Exception {
    // the last complete checkpoint cannot be read: the resampler goes on without the task,
    // as without checkpoints, and every scan is still answered
    Checkpoints checkpoints = Checkpoints.of(RedisCheckpointStore.of(
        "redis://127.0.0.1:" + LocalRedis.deadPort() + "/0", Duration.ofSeconds(1)), 5);
    Run run = run(3, null, checkpoints, 2, 8);
    assertEquals(run.readings.size(), run.answers.size(), "every scan answered");
    assertEquals(1L, run.counted.get("tasks_lost"));
    assertFalse(run.counted.containsKey("rewinds"), "no rewind: " + run.counted);
  }

  @Test
  void duplicatedDelayedAndReorderedMessagesChangeNothing() throws Exception {
    FaultPlan plan = FaultPlan.parse("seed=3,duplicate=0.2,delay=0.2,delayMs=15,reorder=0.2");
    Run run = run(3, plan, null, NONE, 0);
    run.assertEqualsSerial();
    long[] faults = run.faults();
    assertTrue(faults[1] > 0 && faults[2] > 0 && faults[3] > 0,
        "duplicates, delays and reorders were injected: " + java.util.Arrays.toString(faults));
    assertTrue(run.counted.getOrDefault("stale", 0L) > 0, "the duplicates were seen as stale");
    assertFalse(run.counted.containsKey("substituted"), "no particle was lost");
  }

  /** The outcome of one distributed run. */
  private static final class Run {
    final List<LaserReading> readings;
    final SlamProcessor serial;
    final List<Optional<StepResult>> serialSteps = new ArrayList<>();
    final Map<Long, PoseReply> answers = new ConcurrentHashMap<>();
    final Map<String, Long> counted = new ConcurrentHashMap<>();
    final List<TaskPartition> tasks = new ArrayList<>();
    final List<FaultInjectingTransport> faulty = new ArrayList<>();
    int silent = NONE;

    Run(List<LaserReading> readings, SlamConfig config) {
      this.readings = readings;
      this.serial = new SlamProcessor(config);
      for (LaserReading r : readings) {
        serialSteps.add(serial.process(r));
      }
    }

    /** The serial core's best pose at every processed reading. */
    List<Pose2D> bestPoses() {
      return serialSteps.stream().flatMap(Optional::stream).map(StepResult::bestPose).toList();
    }

    long[] faults() {
      long[] sum = new long[4];
      for (FaultInjectingTransport t : faulty) {
        long[] f = t.faults();
        for (int k = 0; k < 4; k++) {
          sum[k] += f[k];
        }
      }
      return sum;
    }

    void assertEqualsSerial() {
      assertEquals(readings.size(), answers.size(), "every scan answered");
      int resampled = 0;
      for (int i = 0; i < readings.size(); i++) {
        Optional<StepResult> s = serialSteps.get(i);
        PoseReply reply = answers.get((long) i);
        if (s.isPresent()) {
          assertEquals(s.get().bestPose(), reply.pose(), "best pose of scan " + i);
          assertArrayEquals(s.get().estimate().covariance(), reply.covariance(), "covariance");
          boolean r = reply.timings().stream()
              .anyMatch(t -> t.name().equals("resampled") && t.millis() == 1);
          assertEquals(s.get().report().resampled(), r, "resampled at scan " + i);
          resampled += r ? 1 : 0;
        }
      }
      assertTrue(resampled >= 3, "the excerpt must resample several times, did " + resampled);
      // the particles the tasks hold at the end are the serial core's, index by index
      List<Particle> expected = serial.particles();
      int held = 0;
      for (TaskPartition t : tasks) {
        if (t == null || t.taskId == silent) {
          continue;
        }
        for (int k = 0; k < t.indices.length; k++) {
          Particle e = expected.get(t.indices[k]);
          Particle got = t.particles[k];
          assertEquals(e.pose(), got.pose(), "pose of particle " + t.indices[k]);
          assertEquals(e.weightSum(), got.weightSum(), "weightSum of particle " + t.indices[k]);
          assertEquals(e.grid().patchIds().length, got.grid().patchIds().length, "map size");
          held++;
        }
      }
      assertEquals(expected.size(), held, "every particle held by exactly one task");
    }
  }

  /**
   * @param silent the task that stops answering from step {@code silentFrom} on, or NONE
   */
  private static Run run(int p, FaultPlan plan, Checkpoints checkpoints, int silent,
      long silentFrom) throws Exception {
    return run(p, plan, checkpoints, silent, silentFrom, TIMEOUT, null);
  }

  private static Run run(int p, FaultPlan plan, Checkpoints checkpoints, int silent,
      long silentFrom, Duration timeout) throws Exception {
    return run(p, plan, checkpoints, silent, silentFrom, timeout, null);
  }

  /**
   * A participant that loses its state of the session at step {@code atStep}, as one whose
   * worker was restarted: {@code dispatcher}, {@code resampler} or {@code scanmatcher-T}.
   */
  private record Restart(String participant, long atStep) {}

  /** The participants of a run; a restarted one is replaced. */
  private static final class Participants {
    DispatchSession dispatcher;
    ResamplerSession resampler;
    Restart restart;
  }

  private static Run run(int p, FaultPlan plan, Checkpoints checkpoints, int silent,
      long silentFrom, Duration timeout, Restart restart) throws Exception {
    return run(p, plan, checkpoints, silent, silentFrom, timeout, restart,
        TestConfigs.acesExcerpt(), TestData.shipped("aces_300.clf"));
  }

  private static Run run(int p, FaultPlan plan, Checkpoints checkpoints, int silent,
      long silentFrom, Duration timeout, Restart restart, SlamConfig config, Path log)
      throws Exception {
    List<LaserReading> readings = LogReaders.read(log);
    Run run = new Run(readings, config);
    run.silent = silent;
    String session = "protocol-" + p + "-" + SESSIONS.incrementAndGet();
    StepEvents events = e -> run.counted.merge(e, 1L, Long::sum);
    ParticleTransport.Opener[] openers = new ParticleTransport.Opener[p + 1];
    for (int k = 0; k <= p; k++) {
      long participant = k - 1;
      openers[k] = (s, n, wait) -> {
        ParticleTransport t = InMemoryParticleTransport.open(s, n);
        if (plan == null) {
          return t;
        }
        FaultInjectingTransport f = new FaultInjectingTransport(t, plan, participant);
        synchronized (run.faulty) {
          run.faulty.add(f);
        }
        return f;
      };
    }
    Participants at = new Participants();
    at.restart = restart;
    at.resampler =
        ResamplerSession.open(session, p, config, openers[0], timeout, events, checkpoints);
    for (int t = 0; t < p; t++) {
      run.tasks.add(openTask(session, t, p, config, openers, timeout, events, checkpoints));
    }
    at.dispatcher =
        new DispatchSession(session, false, config, timeout, p, events, checkpoints);
    // what the dispatcher sends every task, in order: readings, and rewinds before readings
    // done again
    List<Object> toTasks = new ArrayList<>();
    DispatchSession.Out out = new DispatchSession.Out() {
      @Override
      public void odometry(
          String s, int readingIndex, long sequence, LaserReading reading, boolean processed) {}

      @Override
      public void reading(ReadingMessage m) {
        toTasks.add(m);
      }

      @Override
      public void answer(PoseReply reply) {
        run.answers.put(reply.sequence(), reply);
      }

      @Override
      public void refuse(ScanRefusal refusal) {
        throw new AssertionError("a scan of the log was refused: " + refusal);
      }

      @Override
      public void rewind(RewindMessage r) {
        toTasks.add(r);
      }
    };
    try {
      for (int i = 0; i < readings.size(); i++) {
        ScanFrame frame = new ScanFrame(session, i, readings.get(i));
        at.dispatcher.scan(frame);
        at.dispatcher.drain(out);
        while (!toTasks.isEmpty()) {
          Object next = toTasks.remove(0);
          if (next instanceof RewindMessage r) {
            for (int t = 0; t < p; t++) {
              if (t == silent) {
                continue;
              }
              if (run.tasks.get(t) == null) {
                // a restarted task takes the session up again from the rewind's checkpoint
                run.tasks.set(t, openTask(session, t, p, config, openers, timeout, events,
                    checkpoints));
              }
              run.tasks.get(t).rewind(r);
              if (at.resampler == null) {
                at.resampler = ResamplerSession.open(session, p, config, openers[0], timeout,
                    events, checkpoints);
              }
              at.resampler.rewind(r); // each task forwards it; the resampler applies it once
            }
            continue;
          }
          ReadingMessage m = (ReadingMessage) next;
          List<TaskPartition> answering = new ArrayList<>();
          for (int t = 0; t < p; t++) {
            TaskPartition task = run.tasks.get(t);
            if (task != null && restartsNow(at, RejoinMessage.scanMatcher(t), m.step())) {
              task.close();
              run.tasks.set(t, null);
              task = null;
            }
            if (t == silent && m.step() >= silentFrom) {
              continue; // says nothing at all
            }
            if (task == null || !task.isLive()) {
              // outside the session: the bolt asks to be taken in again
              at.dispatcher.rejoin(new RejoinMessage(session, RejoinMessage.scanMatcher(t)));
            } else {
              answering.add(task);
            }
          }
          if (at.resampler != null && restartsNow(at, "resampler", m.step())) {
            at.resampler.close();
            at.resampler = null;
          }
          boolean dispatcherRestarts = restartsNow(at, "dispatcher", m.step());
          step(m, answering, at, dispatcherRestarts, timeout, out);
          if (dispatcherRestarts) {
            // the scans it had are lost with it; the gateway sends its unanswered one again
            at.dispatcher = DispatchSession.resume(session, false, config, timeout, p, events,
                checkpoints);
            at.dispatcher.scan(frame);
          }
          at.dispatcher.drain(out);
        }
      }
    } finally {
      if (at.resampler == null) {
        at.resampler = ResamplerSession.open(session, p, config, openers[0], timeout, events,
            checkpoints);
      }
      at.resampler.end();
      run.tasks.stream().filter(t -> t != null).forEach(TaskPartition::close);
    }
    assertFalse(InMemoryParticleTransport.exists(session), "the session's queues are gone");
    return run;
  }

  private static boolean restartsNow(Participants at, String participant, long step) {
    if (at.restart != null && at.restart.participant().equals(participant)
        && step >= at.restart.atStep()) {
      at.restart = null;
      return true;
    }
    return false;
  }

  private static TaskPartition openTask(String session, int t, int p, SlamConfig config,
      ParticleTransport.Opener[] openers, Duration timeout, StepEvents events,
      Checkpoints checkpoints) throws Exception {
    return TaskPartition.open(session, t, p, config,
        new ParticleUpdater(config, new PatchIds(t + 1)), openers[t + 1], timeout, events,
        checkpoints);
  }

  /**
   * One step as the topology runs it: updates, the resampler's decision, the migration; the
   * dispatcher hears of it (unless it is restarting: then the step's messages are lost), and
   * a step that cannot complete (no resampler) passes its deadline.
   */
  private static void step(ReadingMessage m, List<TaskPartition> tasks, Participants at,
      boolean dispatcherRestarts, Duration timeout, DispatchSession.Out out) throws Exception {
    List<TaskStepReport> reports = new ArrayList<>();
    for (TaskPartition t : tasks) {
      if (t.expects(m)) {
        reports.add(t.update(m));
      }
    }
    ResamplerSession.StepEnd end = null;
    for (TaskStepReport r : reports) {
      Optional<ResamplerSession.Completed> c =
          at.resampler == null ? Optional.empty() : at.resampler.offer(r);
      if (c.isPresent()) {
        end = c.get();
      }
    }
    if (end == null && at.resampler != null) {
      // a task is silent: the step timeout passes
      end = at.resampler.checkTimeout(System.nanoTime() + 2 * timeout.toNanos()).orElseThrow();
    }
    List<Future<ReadyMessage>> ready = new ArrayList<>();
    for (TaskPartition t : tasks) {
      if (reports.stream().anyMatch(r -> r.taskId() == t.taskId)) {
        ready.add(TASK_THREADS.submit(() -> t.migrate(m.step())));
      }
    }
    if (dispatcherRestarts) {
      for (Future<ReadyMessage> f : ready) {
        f.get();
      }
      return;
    }
    if (end instanceof ResamplerSession.Completed done) {
      at.dispatcher.outcome(done.outcome());
    } else if (end instanceof ResamplerSession.Rewound r) {
      at.dispatcher.rewind(r.rewind());
    }
    for (Future<ReadyMessage> f : ready) {
      ReadyMessage r = f.get();
      if (end instanceof ResamplerSession.Rewound) {
        assertFalse(r.completed(), "task " + r.taskId() + " went back instead of step "
            + m.step());
      }
      at.dispatcher.ready(r);
    }
    if (end == null) {
      at.dispatcher.checkTimeout(System.nanoTime() + 4 * timeout.toNanos(), out);
    }
  }
}
