package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.util.ArrayList;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.Optional;
import org.junit.jupiter.api.BeforeAll;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.map.MapBuilder;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.TestData;

/**
 * Matching readings on the published map: the ACES excerpt, mapped by
 * the serial core with the defaults; the map is its processed readings ray-traced along the best
 * path, as the map builder publishes it.
 */
class MapRelocalizerTest {

  private static final SlamConfig CONFIG = SlamConfig.defaults();
  private static final Map<Integer, LaserReading> READINGS = new HashMap<>();
  private static final Map<Integer, Pose2D> PROCESSED = new HashMap<>();
  private static MapBuilder map;

  @BeforeAll
  static void mapTheExcerpt() throws IOException {
    List<LaserReading> log = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    SlamProcessor p = new SlamProcessor(CONFIG);
    for (int k = 0; k < log.size(); k++) {
      READINGS.put(k, log.get(k));
      p.process(log.get(k));
    }
    List<Pose2D> poses = new ArrayList<>();
    List<LaserReading> scans = new ArrayList<>();
    for (TrajectoryNode n = p.bestParticle().node(); n != null; n = n.parent()) {
      PROCESSED.put(n.readingIndex(), n.pose());
      poses.add(0, n.pose());
      scans.add(0, log.get(n.readingIndex()));
    }
    map = new MapBuilder(CONFIG);
    map.update(poses, scans);
  }

  private static MapRelocalizer relocalizer() {
    return new MapRelocalizer(map.grid(), CONFIG, READINGS::get);
  }

  @Test
  void aProcessedReadingsScanFromAGuessCentimetresOffComesBackToItsPoseButRarely() {
    MapRelocalizer r = relocalizer();
    List<String> off = new ArrayList<>();
    for (Map.Entry<Integer, Pose2D> e : PROCESSED.entrySet()) {
      Pose2D pose = e.getValue();
      Pose2D guess = new Pose2D(pose.x() + 0.06, pose.y() - 0.05, pose.theta() + 0.03);
      Optional<Pose2D> found = r.match(e.getKey(), guess);
      assertTrue(found.isPresent(), "reading " + e.getKey());
      Pose2D f = found.get();
      if (Math.hypot(f.x() - pose.x(), f.y() - pose.y()) > 0.02
          || Math.abs(Pose2D.normalizeAngle(f.theta() - pose.theta())) > 0.01) {
        off.add(e.getKey() + ": " + f + " for " + pose);
      }
    }
    // 22 processed readings: one is found 0.13 m off (its walls run nearly one way)
    assertTrue(PROCESSED.size() >= 20, PROCESSED.size() + " processed readings");
    assertTrue(off.size() <= 1, off.toString());
    assertTrue(r.evaluations() > 0);
  }

  @Test
  void aMatchFartherThanTheDeadReckoningCouldBeOffIsNotTaken() {
    MapRelocalizer r = relocalizer();
    // the pose of a processed reading, guessed half a metre and 0.4 rad off: whatever the climb
    // finds from there, it is not a correction of a dead reckoning tied to two matches
    for (Map.Entry<Integer, Pose2D> e : PROCESSED.entrySet()) {
      Pose2D pose = e.getValue();
      Optional<Pose2D> found = r.match(e.getKey(), new Pose2D(pose.x() + 0.5, pose.y(),
          pose.theta() + 0.4));
      found.ifPresent(f -> {
        assertTrue(Math.hypot(f.x() - pose.x() - 0.5, f.y() - pose.y()) <= MapRelocalizer.MAX_SHIFT);
        assertTrue(Math.abs(Pose2D.normalizeAngle(f.theta() - pose.theta() - 0.4))
            <= MapRelocalizer.MAX_SHIFT);
      });
    }
  }

  @Test
  void aReadingWhoseScanWasNotKeptIsNotMatched() {
    assertEquals(Optional.empty(), relocalizer().match(-1, Pose2D.ZERO));
  }
}
