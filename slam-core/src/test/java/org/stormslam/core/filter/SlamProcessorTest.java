package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.HashSet;
import java.util.List;
import java.util.Locale;
import java.util.Optional;
import java.util.Set;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.eval.RelationsMetric;
import org.stormslam.core.eval.RelationsResult;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.output.TrajectoryWriter;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;
import org.stormslam.core.testing.TestData;

/**
 * The serial filter on the shipped {@code data/aces_300.clf}.
 *
 * <p>The regression reference {@code src/test/resources/regression/aces_300_defaults.tum} is the
 * trajectory of a run with the ROS defaults (30 particles, seed 42) on the whole log. When the
 * filter's behaviour changes on purpose, regenerate it from the repository root with
 * <pre>
 *   mvn -o -pl slam-core test -Dtest=SlamProcessorTest -Dregression.regenerate=true
 * </pre>
 * (the run then writes the file instead of comparing with it; commit the new file, and say in
 * the commit why the trajectory changed). The same file comes out of
 * {@code ./stormslam map data/aces_300.clf --serial} as {@code trajectory.tum}.
 */
class SlamProcessorTest {

  private static final Path REFERENCE =
      TestData.repoRoot().resolve("slam-core/src/test/resources/regression/aces_300_defaults.tum");

  private static List<LaserReading> readings;
  private static Run defaults;

  /** What a run leaves: one pose per reading, the reports, the map. */
  private record Run(List<StampedPose> trajectory, List<StepReport> reports, OccupancyMap map) {}

  private static Run run(SlamConfig config, List<LaserReading> input) {
    SlamProcessor p = new SlamProcessor(config);
    List<StepReport> reports = new ArrayList<>();
    for (LaserReading r : input) {
      Optional<SlamProcessor.StepResult> step = p.process(r);
      step.ifPresent(s -> reports.add(s.report()));
    }
    assertEquals(reports.size(), p.steps());
    return new Run(p.trajectory(), reports, p.map());
  }

  @BeforeAll
  static void runDefaults() throws IOException {
    readings = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    defaults = run(SlamConfig.defaults(), readings);
  }

  /** Few particles over the first 200 readings: enough to diverge, quick. */
  private static Run small(long seed) {
    return run(Scans.config(Parameter.particles, 8, Parameter.seed, seed),
        readings.subList(0, 200));
  }

  private static void assertIdentical(List<StampedPose> a, List<StampedPose> b) {
    assertEquals(a.size(), b.size());
    for (int k = 0; k < a.size(); k++) {
      Pose2D p = a.get(k).pose();
      Pose2D q = b.get(k).pose();
      assertEquals(0, Double.compare(a.get(k).stamp(), b.get(k).stamp()));
      assertEquals(0, Double.compare(p.x(), q.x()), "x at reading " + k);
      assertEquals(0, Double.compare(p.y(), q.y()), "y at reading " + k);
      assertEquals(0, Double.compare(p.theta(), q.theta()), "theta at reading " + k);
    }
  }

  /** The ACES excerpt's reading {@code k} moved by (dx, dy). */
  private static LaserReading moved(int k, double dx, double dy) {
    LaserReading r = readings.get(k);
    Pose2D o = r.odometry();
    return new LaserReading(r.stamp(), new Pose2D(o.x() + dx, o.y() + dy, o.theta()), r.laser(),
        r.ranges());
  }

  @Test
  void aReadingOutsideTheMapsExtentIsRefusedWithItsName() {
    SlamProcessor p = new SlamProcessor(SlamConfig.defaults());
    for (LaserReading r : readings.subList(0, 10)) {
      p.process(r);
    }
    // a teleport of 10^7 m once grew every particle's map past what an array can index
    IllegalArgumentException e =
        assertThrows(IllegalArgumentException.class, () -> p.process(moved(10, 1e7, 0)));
    assertEquals(String.format(Locale.ROOT, "reading 10 at %.6f s: odometry (1.00000e+07,"
        + " %.6g) lies outside the map's extent (maxMapExtent 2000.00 m: x in [-1000.00, 1000.00],"
        + " y in [-1000.00, 1000.00])", readings.get(10).stamp(),
        readings.get(10).odometry().y()), e.getMessage());
    assertEquals(10, p.trajectory().size(), "the refused reading left no trace");
    // the square is centred on the initial extent, of side maxMapExtent
    SlamConfig east = Scans.config(Parameter.xmin, 900, Parameter.xmax, 1100);
    assertTrue(MapExtent.refusal(east, moved(0, 1500, 0)).isEmpty());
    assertTrue(MapExtent.refusal(east, moved(0, -500, 0)).isPresent());
    assertTrue(MapExtent.refusal(Scans.config(Parameter.maxMapExtent, 1e6), moved(0, 4e5, 4e5))
        .isEmpty());
  }

  @Test
  void theSameSeedGivesTheSameTrajectoryAndMap() {
    Run a = small(7);
    Run b = small(7);
    assertIdentical(a.trajectory(), b.trajectory());
    assertEquals(a.map().width(), b.map().width());
    assertEquals(a.map().height(), b.map().height());
    assertEquals(a.map().originX(), b.map().originX());
    assertEquals(a.map().originY(), b.map().originY());
    assertArrayEquals(a.map().cells(), b.map().cells());
  }

  @Test
  void anotherSeedGivesAnotherTrajectory() {
    List<StampedPose> a = small(7).trajectory();
    List<StampedPose> b = small(8).trajectory();
    boolean differs = false;
    for (int k = 0; k < a.size() && !differs; k++) {
      differs = !a.get(k).pose().equals(b.get(k).pose());
    }
    assertTrue(differs, "seeds 7 and 8 gave the same trajectory");
  }

  @Test
  void theReadingsBetweenProcessedOnesAreAlsoMatchedOnTheMapUnlessTurnedOff() {
    Run matched = small(7);
    Run reckoned = run(Scans.config(Parameter.particles, 8, Parameter.seed, 7,
        Parameter.matchBetweenSigma, 0), readings.subList(0, 200));
    // the filter itself is the same: the same readings processed, the same weights
    assertEquals(matched.reports().stream().map(r -> r.readingIndex() + " " + r.neff()).toList(),
        reckoned.reports().stream().map(r -> r.readingIndex() + " " + r.neff()).toList());
    Set<Integer> processed = new HashSet<>();
    matched.reports().forEach(r -> processed.add(r.readingIndex()));
    int moved = 0;
    int last = matched.reports().get(matched.reports().size() - 1).readingIndex();
    for (int k = 0; k < 200; k++) {
      boolean same = matched.trajectory().get(k).equals(reckoned.trajectory().get(k));
      if (processed.contains(k) || k > last) {
        assertTrue(same, "reading " + k + " is processed or after the last: not matched");
      } else if (!same) {
        moved++;
      }
    }
    assertTrue(moved > 20, moved + " readings in between moved");
  }

  @Test
  void theTrajectoryHasAPosePerReadingAndTheGateSkipsMost() {
    assertEquals(readings.size(), defaults.trajectory().size());
    for (int k = 0; k < readings.size(); k++) {
      assertEquals(readings.get(k).stamp(), defaults.trajectory().get(k).stamp());
    }
    int steps = defaults.reports().size();
    assertTrue(steps > 10 && steps < readings.size() / 2, steps + " processed readings");
    assertEquals(0, defaults.reports().get(0).readingIndex());
    for (int k = 1; k < steps; k++) {
      assertTrue(defaults.reports().get(k).readingIndex()
          > defaults.reports().get(k - 1).readingIndex());
    }
  }

  @Test
  void resamplingHappens() {
    long resampled = defaults.reports().stream().filter(StepReport::resampled).count();
    assertTrue(resampled > 0, "no resampling in " + defaults.reports().size() + " steps");
    assertTrue(resampled < defaults.reports().size());
    assertEquals(false, defaults.reports().get(0).resampled(), "never on the first reading");
    for (StepReport r : defaults.reports()) {
      assertTrue(r.neff() >= 1 - 1e-9 && r.neff() <= 30 + 1e-9, "neff " + r.neff());
      double threshold = SlamConfig.defaults().resampleThreshold() * 30;
      if (r.resampled()) {
        assertTrue(r.neff() < threshold, "resampled at neff " + r.neff());
      } else if (r.readingIndex() > 0) {
        assertTrue(r.neff() >= threshold, "not resampled at neff " + r.neff());
      }
    }
  }

  @Test
  void theMapHasWallsAndFreeSpace() {
    OccupancyMap m = defaults.map();
    int occupied = 0;
    int free = 0;
    for (byte b : m.cells()) {
      occupied += b == OccupancyMap.OCCUPIED ? 1 : 0;
      free += b == OccupancyMap.FREE ? 1 : 0;
    }
    assertTrue(occupied > 500, occupied + " occupied cells");
    assertTrue(free > 10 * occupied, free + " free cells");
  }

  @Test
  void theDefaultsRunMatchesTheStoredReference() throws IOException {
    if (Boolean.getBoolean("regression.regenerate")) {
      Files.createDirectories(REFERENCE.getParent());
      TrajectoryWriter.writeTum(defaults.trajectory(), REFERENCE);
    }
    List<StampedPose> reference = TrajectoryReader.readTum(REFERENCE);
    List<StampedPose> now = defaults.trajectory();
    assertEquals(reference.size(), now.size());
    for (int k = 0; k < now.size(); k++) {
      Pose2D r = reference.get(k).pose();
      Pose2D p = now.get(k).pose();
      assertEquals(reference.get(k).stamp(), now.get(k).stamp(), 1e-6);
      assertEquals(r.x(), p.x(), 0.001, "x at reading " + k);
      assertEquals(r.y(), p.y(), 0.001, "y at reading " + k);
      assertEquals(0, Pose2D.normalizeAngle(r.theta() - p.theta()), Math.toRadians(0.1),
          "heading at reading " + k);
    }
  }

  /**
   * Measured with the current code (the defaults, seed 42): translation 0.0513 ± 0.0480 m,
   * rotation 2.04 ± 2.24°, over the 36 relations of {@code data/aces.relations} that fall in
   * the 300 s of the log. The bounds leave a margin for deliberate small changes, not for a
   * broken filter (published GMapping on all of ACES: 0.060 m).
   */
  @Test
  void theRelationsErrorIsSmall() throws IOException {
    RelationsResult r =
        RelationsMetric.evaluate(defaults.trajectory(), TestData.shipped("aces.relations"));
    assertEquals(36, r.used(), r.format());
    assertTrue(r.transMean() < 0.06, r.format());
    assertTrue(r.rotMeanDeg() < 3.0, r.format());
  }
}
