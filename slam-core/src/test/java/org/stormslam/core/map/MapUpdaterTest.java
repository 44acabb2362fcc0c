package org.stormslam.core.map;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.HashSet;
import java.util.Set;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;

/**
 * Cells of 0.5 m; the robot at the centre of cell (0, 0), i.e. (0.25, 0.25). Laser rangeMax 10,
 * maxUrange 1 (so maxRange = 9.99).
 */
class MapUpdaterTest {

  private static final SlamConfig CONFIG =
      Scans.config(Parameter.delta, 0.5, Parameter.maxUrange, 1.0);
  private static final Pose2D ROBOT = new Pose2D(0.25, 0.25, 0);

  private static PatchedGrid grid() {
    return new PatchedGrid(0.5, -5, -5, 5, 5);
  }

  private static BeamSet oneBeam(double angle, float range) {
    return oneBeam(angle, range, CONFIG);
  }

  private static BeamSet oneBeam(double angle, float range, SlamConfig config) {
    LaserParams laser = new LaserParams(1, angle, 1, 0, 10, Pose2D.ZERO);
    return new BeamSet(new LaserReading(0, Pose2D.ZERO, laser, new float[] {range}), config);
  }

  private static int visits(PatchedGrid g, int i, int j) {
    Patch p = g.patchAt(i, j);
    return p == null ? 0 : p.visits(Patch.cellIndex(i, j));
  }

  private static int hits(PatchedGrid g, int i, int j) {
    Patch p = g.patchAt(i, j);
    return p == null ? 0 : p.hits(Patch.cellIndex(i, j));
  }

  /** Cells with any visit in [-20, 20]². */
  private static Set<String> touched(PatchedGrid g) {
    Set<String> s = new HashSet<>();
    for (int j = -20; j <= 20; j++) {
      for (int i = -20; i <= 20; i++) {
        if (visits(g, i, j) > 0) {
          s.add(i + "," + j);
        }
      }
    }
    return s;
  }

  @Test
  void registerHitsTouchesOnlyTheEndpointCell() {
    PatchedGrid g = grid();
    // 0.875 m along +x: endpoint (1.125, 0.25), cell (2, 0), offset (−0.125, 0) from its centre
    MapUpdater.registerHits(g, oneBeam(0, 0.875f), ROBOT, new PatchIds(0));
    assertEquals(Set.of("2,0"), touched(g));
    assertEquals(1, hits(g, 2, 0));
    Patch p = g.patchAt(2, 0);
    assertEquals(-0.125f, p.meanX(Patch.cellIndex(2, 0)), 1e-7);
    assertEquals(0f, p.meanY(Patch.cellIndex(2, 0)), 1e-7);
  }

  @Test
  void registerHitsIgnoresCutBeams() {
    PatchedGrid g = grid();
    MapUpdater.registerHits(g, oneBeam(0, 5f), ROBOT, new PatchIds(0)); // above maxUrange
    MapUpdater.registerHits(g, oneBeam(0, 10f), ROBOT, new PatchIds(0)); // no return
    assertEquals(Set.of(), touched(g));
  }

  @Test
  void registerHitsUsesTheRobotPose() {
    PatchedGrid g = grid();
    // robot at (-0.75, 0.75) facing +y: a 1 m beam ends at (-0.75, 1.75), cell (-2, 3)
    MapUpdater.registerHits(g, oneBeam(0, 1f), new Pose2D(-0.75, 0.75, Math.PI / 2),
        new PatchIds(0));
    assertEquals(Set.of("-2,3"), touched(g));
  }

  @Test
  void registerTracedVisitsTheBresenhamCellsThenRegistersTheHit() {
    PatchedGrid g = grid();
    // to the centre of cell (3, 2): Bresenham (0,0) (1,1) (2,1), then (3,2)
    double dx = 1.5;
    double dy = 1.0;
    BeamSet b = oneBeam(Math.atan2(dy, dx), (float) Math.hypot(dx, dy),
        Scans.config(Parameter.delta, 0.5, Parameter.maxUrange, 5.0));
    MapUpdater.registerTraced(g, b, ROBOT, new PatchIds(0));
    assertEquals(Set.of("0,0", "1,1", "2,1", "3,2"), touched(g));
    assertEquals(1, visits(g, 0, 0));
    assertEquals(0, hits(g, 0, 0));
    assertEquals(0, hits(g, 1, 1));
    assertEquals(0, hits(g, 2, 1));
    assertEquals(1, visits(g, 3, 2));
    assertEquals(1, hits(g, 3, 2));
  }

  @Test
  void registerTracedAlongAnAxis() {
    PatchedGrid g = grid();
    // −x, 0.875 m: from cell (0, 0) to (−2, 0): endpoint (−0.625, 0.25)
    MapUpdater.registerTraced(g, oneBeam(Math.PI, 0.875f), ROBOT, new PatchIds(0));
    assertEquals(Set.of("0,0", "-1,0", "-2,0"), touched(g));
    assertEquals(1, hits(g, -2, 0));
    assertEquals(0, hits(g, -1, 0));
  }

  @Test
  void cutBeamsClearUpToMaxUrangeExcludingTheLastCellAndHitNothing() {
    for (float r : new float[] {5f, 10f, Float.POSITIVE_INFINITY}) {
      PatchedGrid g = grid();
      // traced to 1 m: end (1.25, 0.25), cell (2, 0): visits (0,0), (1,0) only
      MapUpdater.registerTraced(g, oneBeam(0, r), ROBOT, new PatchIds(0));
      assertEquals(Set.of("0,0", "1,0"), touched(g), "range " + r);
      assertEquals(0, hits(g, 1, 0));
    }
  }

  @Test
  void aHitInTheRobotsOwnCellIsRegisteredWithoutFreeSpace() {
    PatchedGrid g = grid();
    MapUpdater.registerTraced(g, oneBeam(0, 0.125f), ROBOT, new PatchIds(0));
    assertEquals(Set.of("0,0"), touched(g));
    assertEquals(1, visits(g, 0, 0));
    assertEquals(1, hits(g, 0, 0));
  }

  @Test
  void theLaserOriginIsTheMountingPoint() {
    PatchedGrid g = grid();
    // laser mounted 1 m ahead of the robot: the trace starts in cell (2, 0)
    LaserParams laser = new LaserParams(1, 0, 1, 0, 10, new Pose2D(1, 0, 0));
    BeamSet b = new BeamSet(new LaserReading(0, Pose2D.ZERO, laser, new float[] {1f}), CONFIG);
    MapUpdater.registerTraced(g, b, ROBOT, new PatchIds(0));
    assertEquals(Set.of("2,0", "3,0", "4,0"), touched(g));
    assertEquals(1, hits(g, 4, 0));
  }
}
