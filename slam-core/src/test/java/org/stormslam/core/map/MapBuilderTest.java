package org.stormslam.core.map;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.input.CarmenLogReader;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.testing.Scans;
import org.stormslam.core.testing.TestData;

class MapBuilderTest {

  private static final double DELTA = 0.1;
  /** The walls of the room run along cell centres: x, y = ±2.05. */
  private static final double WALL = 2.05;

  private static final LaserParams LASER =
      new LaserParams(360, -Math.PI, Math.PI / 180, 0, 20, Pose2D.ZERO);

  private static byte at(OccupancyMap m, double x, double y) {
    int i = (int) Math.floor((x - m.originX()) / m.resolution());
    int j = (int) Math.floor((y - m.originY()) / m.resolution());
    return m.cell(i, j);
  }

  @Test
  void aBoxRoomHasOccupiedWallsAndAFreeInterior() {
    SlamConfig config = Scans.config(Parameter.delta, DELTA);
    List<Pose2D> poses = List.of(new Pose2D(0.02, 0.03, 0), new Pose2D(-0.5, 0.4, 1.0));
    List<LaserReading> readings = poses.stream()
        .map(p -> Scans.reading(0, p, LASER, Scans.boxRoom(LASER, p, -WALL, -WALL, WALL, WALL)))
        .toList();
    OccupancyMap m = MapBuilder.build(poses, readings, config);
    for (double t = -1.5; t <= 1.5; t += DELTA) {
      assertEquals(OccupancyMap.OCCUPIED, at(m, WALL, t), "east wall at " + t);
      assertEquals(OccupancyMap.OCCUPIED, at(m, -WALL, t), "west wall at " + t);
      assertEquals(OccupancyMap.OCCUPIED, at(m, t, WALL), "north wall at " + t);
      assertEquals(OccupancyMap.OCCUPIED, at(m, t, -WALL), "south wall at " + t);
      assertEquals(OccupancyMap.UNKNOWN, at(m, WALL + 0.5, t), "behind the east wall");
    }
    for (double x = -1.45; x <= 1.45; x += DELTA) {
      for (double y = -1.45; y <= 1.45; y += DELTA) {
        assertEquals(OccupancyMap.FREE, at(m, x, y), "interior at " + x + ", " + y);
      }
    }
  }

  @Test
  void noReturnBeamsClearFreeSpaceUpToMaxUrange() {
    SlamConfig config = Scans.config(Parameter.delta, DELTA, Parameter.maxUrange, 1.0);
    float[] ranges = new float[LASER.beamCount()];
    java.util.Arrays.fill(ranges, Float.POSITIVE_INFINITY);
    ranges[180] = 20f; // at rangeMax: also no return (beam 180 points along +x)
    Pose2D pose = new Pose2D(0.05, 0.05, 0);
    OccupancyMap m = MapBuilder.build(List.of(pose),
        List.of(Scans.reading(0, pose, LASER, ranges)), config);
    int occupied = 0;
    for (byte b : m.cells()) {
      occupied += b == OccupancyMap.OCCUPIED ? 1 : 0;
    }
    assertEquals(0, occupied);
    assertEquals(OccupancyMap.FREE, at(m, 0.55, 0.05));
    assertEquals(OccupancyMap.FREE, at(m, 0.95, 0.05));
    assertEquals(OccupancyMap.FREE, at(m, -0.85, 0.05));
    assertEquals(OccupancyMap.FREE, at(m, 0.05, 0.75));
    assertEquals(OccupancyMap.UNKNOWN, at(m, 1.25, 0.05), "beyond maxUrange");
    assertEquals(OccupancyMap.UNKNOWN, at(m, 0.05, -1.35));
    assertTrue(m.width() > 0);
  }

  @Test
  void posesAndReadingsMustPair() {
    Pose2D p = Pose2D.ZERO;
    LaserReading r = Scans.reading(0, p, LASER, Scans.boxRoom(LASER, p, -1, -1, 1, 1));
    assertThrows(IllegalArgumentException.class,
        () -> MapBuilder.build(List.of(p, p), List.of(r), SlamConfig.defaults()));
  }

  /**
   * One builder fed a trajectory that grows, changes late, changes early and changes before
   * every snapshot it keeps: each map equals a fresh build of the same trajectory, and growing
   * costs only the new readings.
   */
  @Test
  void rebuildingAsTheTrajectoryChangesEqualsBuildingAfresh() throws Exception {
    SlamConfig config = SlamConfig.defaults();
    List<LaserReading> log = CarmenLogReader.read(TestData.shipped("aces_300.clf"));
    MapBuilder builder = new MapBuilder(config);

    assertBuildsAfresh(builder, path(log, 40, 40, 0), log, config);
    assertBuildsAfresh(builder, path(log, 70, 70, 0), log, config);
    assertEquals(70, builder.readingsRegistered(), "growing registers only the new readings");

    assertBuildsAfresh(builder, path(log, 80, 50, 0.1), log, config); // back to snapshot 48
    assertEquals(70 + 80 - 48, builder.readingsRegistered());
    assertBuildsAfresh(builder, path(log, 90, 20, -0.2), log, config); // back to snapshot 16
    assertBuildsAfresh(builder, path(log, 60, 3, 0.3), log, config); // before any snapshot
    assertBuildsAfresh(builder, path(log, 60, 3, 0.3), log, config); // unchanged

    int n = log.size();
    assertBuildsAfresh(builder, path(log, n, n, 0), log, config);
    int kept = MapBuilder.SNAPSHOT_EVERY * MapBuilder.SNAPSHOTS_KEPT;
    // a change older than every snapshot kept starts from an empty grid
    long before = builder.readingsRegistered();
    assertBuildsAfresh(builder, path(log, n, n - kept - 20, 0.05), log, config);
    assertEquals(before + n, builder.readingsRegistered());
  }

  /**
   * The first {@code length} readings at their odometry poses, shifted in x by {@code shift}
   * from reading {@code from} on.
   */
  private static List<Pose2D> path(List<LaserReading> log, int length, int from, double shift) {
    List<Pose2D> poses = new ArrayList<>();
    for (int k = 0; k < length; k++) {
      Pose2D o = log.get(k).odometry();
      poses.add(k < from ? o : new Pose2D(o.x() + shift, o.y(), o.theta()));
    }
    return poses;
  }

  private static void assertBuildsAfresh(
      MapBuilder builder, List<Pose2D> poses, List<LaserReading> log, SlamConfig config) {
    List<LaserReading> readings = log.subList(0, poses.size());
    OccupancyMap incremental = builder.update(poses, readings);
    OccupancyMap fresh = MapBuilder.build(poses, readings, config);
    assertEquals(fresh.width(), incremental.width());
    assertEquals(fresh.height(), incremental.height());
    assertEquals(fresh.originX(), incremental.originX());
    assertEquals(fresh.originY(), incremental.originY());
    assertTrue(Arrays.equals(fresh.cells(), incremental.cells()), "cells differ");
  }
}
