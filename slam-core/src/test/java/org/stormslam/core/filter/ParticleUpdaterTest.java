package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.util.ArrayList;
import java.util.HashSet;
import java.util.List;
import java.util.Set;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.matching.ScanMatcher;
import org.stormslam.core.motion.MotionModel;
import org.stormslam.core.random.CounterRng;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;
import org.stormslam.core.testing.TestData;

/**
 * The "distributed ≡ serial" invariant at the core level: the particles split over tasks, each
 * with its own {@link ParticleUpdater} and patch-id namespace, end bit-identical to one updater
 * over all of them — including resampling, where descendants move to other tasks as exported
 * patches.
 */
class ParticleUpdaterTest {

  private static final int N = 10;
  /**
   * 40 readings of aces_300 from reading 120: the robot stands still for the first ~128
   * readings of the log, where every particle would stay identical (zero motion, zero noise)
   * and the invariant would hold trivially; it starts driving at about reading 128.
   */
  private static final int FIRST = 120;
  private static final int READINGS = 40;
  /** Every reading processed; resampling forced at these steps. */
  private static final Set<Long> RESAMPLE_AT = Set.of(12L, 25L, 33L);
  private static final SlamConfig CONFIG = Scans.config(Parameter.particles, N,
      Parameter.linearUpdate, 0, Parameter.angularUpdate, 0, Parameter.xmin, -20,
      Parameter.ymin, -20, Parameter.xmax, 20, Parameter.ymax, 20);

  private static List<LaserReading> readings;
  private static Tasks serial;

  @BeforeAll
  static void readAndRunSerially() throws IOException {
    readings = CarmenLogReader.read(TestData.shipped("aces_300.clf"))
        .subList(FIRST, FIRST + READINGS);
    serial = new Tasks(new int[][] {{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}, 0);
    run(serial);
  }

  /** A set of tasks, each owning some global particle indices. */
  private static final class Tasks {
    final int[][] owned;
    final ParticleUpdater[] updaters;
    final Particle[][] particles;

    Tasks(int[][] owned, int firstNamespace) {
      this.owned = owned;
      this.updaters = new ParticleUpdater[owned.length];
      this.particles = new Particle[owned.length][];
      for (int t = 0; t < owned.length; t++) {
        updaters[t] = new ParticleUpdater(CONFIG, new PatchIds(firstNamespace + t));
      }
    }

    /** The particle with global index i. */
    Particle get(int i) {
      for (int t = 0; t < owned.length; t++) {
        for (int k = 0; k < owned[t].length; k++) {
          if (owned[t][k] == i) {
            return particles[t][k];
          }
        }
      }
      throw new IllegalArgumentException("no particle " + i);
    }
  }

  /**
   * Runs the readings through the tasks, resampling at {@link #RESAMPLE_AT} with parents from
   * the weights; a descendant on the same task as its parent shares the map copy-on-write, one
   * on another task receives it as exported patches.
   */
  private static void run(Tasks tasks) {
    for (int t = 0; t < tasks.owned.length; t++) {
      tasks.particles[t] = new Particle[tasks.owned[t].length];
    }
    UpdateGate gate = new UpdateGate(CONFIG);
    Pose2D previous = null;
    long step = 0;
    for (int r = 0; r < readings.size(); r++) {
      LaserReading reading = readings.get(r);
      assertTrue(gate.accept(reading), "every reading is processed");
      if (step == 0) {
        for (int t = 0; t < tasks.owned.length; t++) {
          for (int k = 0; k < tasks.owned[t].length; k++) {
            tasks.particles[t][k] = ParticleUpdater.initialParticle(CONFIG, reading.odometry());
          }
        }
      }
      for (int t = 0; t < tasks.owned.length; t++) {
        tasks.updaters[t].update(step, r, reading, previous, gate.motionNoise(),
            tasks.owned[t], tasks.particles[t]);
      }
      if (RESAMPLE_AT.contains(step)) {
        resample(tasks, step);
      }
      previous = reading.odometry();
      step++;
    }
  }

  private static int taskOf(Tasks tasks, int i) {
    for (int t = 0; t < tasks.owned.length; t++) {
      for (int g : tasks.owned[t]) {
        if (g == i) {
          return t;
        }
      }
    }
    throw new IllegalArgumentException();
  }

  private static void resample(Tasks tasks, long step) {
    double[] logWeights = new double[N];
    for (int i = 0; i < N; i++) {
      logWeights[i] = tasks.get(i).logWeight();
    }
    int[] parents = new LowVarianceResampler().parents(
        Weights.normalize(logWeights, CONFIG.ogain()), CONFIG.seed(), step);
    Particle[] next = new Particle[N];
    for (int j = 0; j < N; j++) {
      Particle parent = tasks.get(parents[j]);
      if (taskOf(tasks, parents[j]) == taskOf(tasks, j)) {
        next[j] = parent.descendant(false);
      } else {
        List<PlacedPatch> sent = parent.grid().export();
        PatchedGrid received = PatchedGrid.fromPatches(CONFIG.delta(), CONFIG.xmin(),
            CONFIG.ymin(), CONFIG.xmax(), CONFIG.ymax(), sent);
        next[j] = new Particle(parent.pose(), 0, parent.weightSum(), received, parent.node());
      }
    }
    for (int t = 0; t < tasks.owned.length; t++) {
      for (int k = 0; k < tasks.owned[t].length; k++) {
        tasks.particles[t][k] = next[tasks.owned[t][k]];
      }
    }
  }

  @Test
  void anyPartitionOfTheParticlesGivesBitIdenticalResults() {
    Tasks split = new Tasks(new int[][] {{0, 1, 2}, {3, 4, 5, 6}, {7, 8, 9}}, 1);
    run(split);
    Tasks shuffled = new Tasks(new int[][] {{9, 0}, {5}, {2, 7, 4, 1}, {3, 8, 6}}, 10);
    run(shuffled);
    for (Tasks other : List.of(split, shuffled)) {
      for (int i = 0; i < N; i++) {
        Particle a = serial.get(i);
        Particle b = other.get(i);
        assertEquals(a.pose(), b.pose(), "pose of particle " + i); // records: bitwise doubles
        assertEquals(0, Double.compare(a.logWeight(), b.logWeight()), "logWeight " + i);
        assertEquals(0, Double.compare(a.weightSum(), b.weightSum()), "weightSum " + i);
        assertSameTrajectory(a.node(), b.node());
        assertSameMap(a.grid(), b.grid());
      }
    }
  }

  @Test
  void theParticlesActuallyDiffer() {
    // otherwise the invariant above would hold trivially
    Set<Pose2D> poses = new HashSet<>();
    Set<Double> sums = new HashSet<>();
    for (int i = 0; i < N; i++) {
      poses.add(serial.get(i).pose());
      sums.add(serial.get(i).weightSum());
    }
    assertTrue(poses.size() > 1, "distinct poses: " + poses.size());
    assertTrue(sums.size() > 1, "distinct weight sums: " + sums.size());
    for (int i = 0; i < N; i++) {
      assertEquals(READINGS, serial.get(i).node().depth());
      assertTrue(serial.get(i).weightSum() < 0);
    }
  }

  @Test
  void aParticlesResultDoesNotDependOnItsPositionInTheCall() {
    // the same particle (global index 4) alone, or last in a call, or first
    Pose2D alone = onlyParticleFour(new int[] {4});
    assertEquals(alone, onlyParticleFour(new int[] {1, 2, 4}));
    assertEquals(alone, onlyParticleFour(new int[] {4, 8}));
    assertNotEquals(alone, onlyParticleFour(new int[] {5}), "index 5 draws other noise");
  }

  /** Pose of the particle with global index 4 (else the first) after readings 10..19. */
  private static Pose2D onlyParticleFour(int[] indices) {
    ParticleUpdater u = new ParticleUpdater(CONFIG, new PatchIds(0));
    Particle[] ps = new Particle[indices.length];
    UpdateGate gate = new UpdateGate(CONFIG);
    Pose2D previous = null;
    for (int r = 10; r < 20; r++) {
      LaserReading reading = readings.get(r);
      gate.accept(reading);
      if (r == 10) {
        for (int k = 0; k < ps.length; k++) {
          ps[k] = ParticleUpdater.initialParticle(CONFIG, reading.odometry());
        }
      }
      u.update(r - 10, r, reading, previous, gate.motionNoise(), indices, ps);
      previous = reading.odometry();
    }
    for (int k = 0; k < indices.length; k++) {
      if (indices[k] == 4) {
        return ps[k].pose();
      }
    }
    return ps[0].pose();
  }

  @Test
  void bothProposalsClimbFromAMotionSampleAndOnlyTheImprovedOneDrawsAroundTheMatch() {
    LaserReading first = readings.get(12);
    LaserReading second = readings.get(16); // the robot is driving
    Pose2D noise = new Pose2D(0.02, 0.01, 0.01);
    for (int improved : new int[] {0, 1}) {
      SlamConfig c = CONFIG.with(Parameter.improvedProposal, improved);
      ParticleUpdater u = new ParticleUpdater(c, new PatchIds(0));
      Particle p = ParticleUpdater.initialParticle(c, first.odometry());
      u.update(0, 0, first, null, Pose2D.ZERO, new int[] {3}, new Particle[] {p});
      Particle before = p.descendant(false); // the map as it was, copy-on-write
      u.update(1, 1, second, first.odometry(), noise, new int[] {3}, new Particle[] {p});

      CounterRng rng = new CounterRng(c.seed(), 1, 3);
      ScanMatcher matcher = new ScanMatcher(c);
      BeamSet beams = new BeamSet(second, c);
      Pose2D guess =
          MotionModel.sample(before.pose(), first.odometry(), second.odometry(), noise, rng);
      ScanMatcher.Match match = matcher.match(before.grid(), beams, guess);
      Pose2D pose = match.pose();
      double l = matcher.likelihood(before.grid(), beams, pose);
      if (improved == 1) {
        ImprovedProposal.Draw d =
            new ImprovedProposal(matcher, c.llsamplerange(), c.lasamplerange()).draw(
                before.grid(), beams, match.pose(), before.pose(),
                second.odometry().ominus(first.odometry()), noise, rng);
        assertNotEquals(pose, d.pose());
        pose = d.pose();
        l = d.logWeight();
      }
      assertEquals(pose, p.pose(), "improvedProposal " + improved);
      assertEquals(0, Double.compare(l, p.logWeight()), "improvedProposal " + improved);
    }
  }

  @Test
  void stepZeroOnlyRegistersTheReading() {
    LaserReading first = readings.get(0);
    Particle p = ParticleUpdater.initialParticle(CONFIG, first.odometry());
    ParticleUpdater u = new ParticleUpdater(CONFIG, new PatchIds(0));
    ParticleUpdater.Work w = u.update(0, 0, first, null, Pose2D.ZERO, new int[] {0},
        new Particle[] {p});
    assertEquals(0, w.scoreEvaluations());
    assertEquals(first.odometry(), p.pose());
    assertEquals(0, p.logWeight());
    assertEquals(0, p.weightSum());
    assertEquals(1, p.node().depth());
    assertEquals(0, p.node().readingIndex());
    assertEquals(first.stamp(), p.node().stamp());
    assertTrue(p.grid().export().size() > 0, "hits registered");
    // a second step matches: evaluations counted, log-weight and weightSum grow alike
    ParticleUpdater.Work w2 = u.update(1, 1, readings.get(1), first.odometry(),
        new Pose2D(0.01, 0.01, 0.01), new int[] {0}, new Particle[] {p});
    assertTrue(w2.scoreEvaluations() > 0);
    assertTrue(p.logWeight() < 0);
    assertEquals(p.logWeight(), p.weightSum());
    assertEquals(2, p.node().depth());
  }

  private static void assertSameTrajectory(TrajectoryNode a, TrajectoryNode b) {
    while (a != null || b != null) {
      assertTrue(a != null && b != null, "trajectories of different length");
      assertEquals(a.readingIndex(), b.readingIndex());
      assertEquals(a.pose(), b.pose());
      a = a.parent();
      b = b.parent();
    }
  }

  private static void assertSameMap(PatchedGrid a, PatchedGrid b) {
    OccupancyMap ma = a.render(CONFIG.occThresh());
    OccupancyMap mb = b.render(CONFIG.occThresh());
    assertEquals(ma.width(), mb.width());
    assertEquals(ma.height(), mb.height());
    assertEquals(ma.originX(), mb.originX());
    assertEquals(ma.originY(), mb.originY());
    assertArrayEquals(ma.cells(), mb.cells());
    List<PlacedPatch> pa = a.export();
    List<PlacedPatch> pb = b.export();
    assertEquals(pa.size(), pb.size());
    for (int k = 0; k < pa.size(); k++) {
      Patch x = pa.get(k).patch();
      Patch y = pb.get(k).patch();
      assertEquals(pa.get(k).pi(), pb.get(k).pi());
      assertEquals(pa.get(k).pj(), pb.get(k).pj());
      assertArrayEquals(x.visitsCopy(), y.visitsCopy());
      assertArrayEquals(x.hitsCopy(), y.hitsCopy());
      assertArrayEquals(x.meanXCopy(), y.meanXCopy());
      assertArrayEquals(x.meanYCopy(), y.meanYCopy());
    }
  }
}
