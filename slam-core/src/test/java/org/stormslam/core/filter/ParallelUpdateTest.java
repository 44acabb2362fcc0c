package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.params.ParameterizedTest;
import org.junit.jupiter.params.provider.ValueSource;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

/**
 * The serial core on several threads gives the single-threaded result bit for bit: every
 * step's best particle, estimate, Neff, resampling decision and score evaluations, the final
 * particles, the trajectory and the map — on the ACES excerpt (ROS defaults, 30 particles, the
 * run of the regression reference) and on the Simbad run (640 beams, every reading).
 */
class ParallelUpdateTest {

  /** Everything a run decides (timings excepted). */
  private record Run(List<Object> steps, List<Object> particles, List<StampedPose> trajectory,
      OccupancyMap map, long resamplings, Map<Long, Patch> patches) {}

  private static Run run(SlamConfig config, List<LaserReading> readings, int threads) {
    try (SlamProcessor p = new SlamProcessor(config, threads)) {
      List<Object> steps = new ArrayList<>();
      long resamplings = 0;
      for (LaserReading r : readings) {
        var step = p.process(r);
        if (step.isPresent()) {
          var s = step.get();
          StepReport rep = s.report();
          resamplings += rep.resampled() ? 1 : 0;
          steps.add(List.of(rep.readingIndex(), rep.scoreEvaluations(), rep.resampled(),
              rep.neff(), s.best(), s.bestPose(), s.estimate().mean(),
              List.of(s.estimate().covariance()[0], s.estimate().covariance()[4],
                  s.estimate().covariance()[8])));
        }
      }
      List<Object> particles = new ArrayList<>();
      Map<Long, Patch> patches = new HashMap<>();
      for (Particle q : p.particles()) {
        particles.add(List.of(q.pose(), q.logWeight(), q.weightSum(), q.node().depth()));
        for (PatchedGrid.PlacedPatch pp : q.grid().placedPatches()) {
          Patch before = patches.putIfAbsent(pp.patch().id(), pp.patch());
          assertTrue(before == null || before == pp.patch(),
              "patch id " + pp.patch().id() + " names two patches");
        }
      }
      return new Run(steps, particles, p.trajectory(), p.map(), resamplings, patches);
    }
  }

  private static void assertSameRun(Run expected, Run actual) {
    assertEquals(expected.steps().size(), actual.steps().size());
    for (int k = 0; k < expected.steps().size(); k++) {
      assertEquals(expected.steps().get(k), actual.steps().get(k), "step " + k);
    }
    assertEquals(expected.particles(), actual.particles());
    assertEquals(expected.trajectory(), actual.trajectory());
    OccupancyMap a = expected.map();
    OccupancyMap b = actual.map();
    assertEquals(List.of(a.width(), a.height(), a.originX(), a.originY()),
        List.of(b.width(), b.height(), b.originX(), b.originY()));
    assertArrayEquals(a.cells(), b.cells());
    assertEquals(expected.patches().size(), actual.patches().size(), "distinct patches held");
  }

  private static Run aces1;
  private static Run simbad1;

  private static List<LaserReading> aces() throws IOException {
    return LogReaders.read(TestData.shipped("aces_300.clf"));
  }

  private static SlamConfig simbadConfig() {
    return SlamConfigLoader.load(TestData.repoRoot().resolve("config/paper-simbad.yaml"))
        .with(Parameter.particles, 20);
  }

  private static List<LaserReading> simbad() throws IOException {
    return LogReaders.read(TestData.sharedOrSkip("simbad/simbad_1.txt")).subList(0, 100);
  }

  private static synchronized Run acesOnOneThread() throws IOException {
    if (aces1 == null) {
      aces1 = run(SlamConfig.defaults(), aces(), 1);
      assertTrue(aces1.resamplings() >= 2, aces1.resamplings() + " resamplings");
    }
    return aces1;
  }

  private static synchronized Run simbadOnOneThread() throws IOException {
    if (simbad1 == null) {
      simbad1 = run(simbadConfig(), simbad(), 1);
      assertTrue(simbad1.resamplings() >= 2, simbad1.resamplings() + " resamplings");
    }
    return simbad1;
  }

  @ParameterizedTest(name = "ACES excerpt, ROS defaults, T = {0}")
  @ValueSource(ints = {1, 2, 3})
  void acesOnTThreadsEqualsOneThread(int threads) throws IOException {
    Run reference = acesOnOneThread();
    assertSameRun(reference, run(SlamConfig.defaults(), aces(), threads));
  }

  @ParameterizedTest(name = "Simbad 640 beams, T = {0}")
  @ValueSource(ints = {1, 2, 3})
  void simbadOnTThreadsEqualsOneThread(int threads) throws IOException {
    Run reference = simbadOnOneThread();
    assertSameRun(reference, run(simbadConfig(), simbad(), threads));
  }

  @Test
  void moreThreadsThanParticlesIsFine() throws IOException {
    List<LaserReading> readings = aces().subList(0, 120);
    SlamConfig three = SlamConfig.defaults().with(Parameter.particles, 3);
    assertSameRun(run(three, readings, 1), run(three, readings, 8));
  }

  @Test
  void noThreadsIsRefused() {
    IllegalArgumentException e = assertThrows(IllegalArgumentException.class,
        () -> new SlamProcessor(SlamConfig.defaults(), 0));
    assertTrue(e.getMessage().contains("threads"), e.getMessage());
  }

  @Test
  void oneThreadAllocatesFromNamespaceZeroAsBefore() throws IOException {
    for (Patch patch : acesOnOneThread().patches().values()) {
      assertEquals(0L, patch.id() >>> 48, "patch " + patch.id());
    }
  }
}
