package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.util.List;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.matching.WindowSearch;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

/**
 * The serial filter on {@code testdata/degraded/aces_300_slip50.clf}: the shipped ACES excerpt
 * with half of every in-place turn left out of the odometry ({@code ./stormslam degrade
 * data/aces_300.clf OUT --turn-slip 0.5}), against the filter's own trajectory on the clean
 * excerpt. The hill climber alone cannot find the turns the odometry missed; the correlative
 * window search can.
 */
class DegradedOdometryTest {

  private static List<StampedPose> clean;
  private static List<LaserReading> slipped;

  private static List<StampedPose> run(SlamConfig config, List<LaserReading> input) {
    SlamProcessor p = new SlamProcessor(config);
    input.forEach(p::process);
    return p.trajectory();
  }

  /** The largest distance between the two trajectories' positions, reading by reading. */
  private static double worstDistance(List<StampedPose> a, List<StampedPose> b) {
    assertEquals(a.size(), b.size());
    double worst = 0;
    for (int k = 0; k < a.size(); k++) {
      Pose2D p = a.get(k).pose();
      Pose2D q = b.get(k).pose();
      worst = Math.max(worst, Math.hypot(p.x() - q.x(), p.y() - q.y()));
    }
    return worst;
  }

  @BeforeAll
  static void runClean() throws IOException {
    clean = run(SlamConfig.defaults(), CarmenLogReader.read(TestData.shipped("aces_300.clf")));
    slipped = CarmenLogReader.read(
        TestData.repoRoot().resolve("testdata/degraded/aces_300_slip50.clf"));
  }

  @Test
  void withoutTheWindowSearchTheMissingHalfTurnsBendTheTrajectoryByAMetre() {
    SlamConfig reference = SlamConfig.defaults().with(Parameter.correlativeScore, 0);
    assertTrue(WindowSearch.enabled(SlamConfig.defaults()));
    assertTrue(worstDistance(clean, run(reference, slipped)) > 1.0);
  }

  @Test
  void withTheDefaultWindowSearchTheTrajectoryStaysWithinAQuarterMetreOfTheCleanOne() {
    double worst = worstDistance(clean, run(SlamConfig.defaults(), slipped));
    assertTrue(worst < 0.25, "worst distance " + worst + " m");
  }
}
