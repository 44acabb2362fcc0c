package org.stormslam.core.map;

import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.BeamSet;
import org.stormslam.core.sensor.LaserReading;

/**
 * Builds the map a person sees, as the ROS node does: the processed readings registered with ray
 * tracing along one particle's trajectory (free space, hits, "no return" beams clearing up to
 * maxUrange), rendered with occ_thresh. Particle maps carry hits only, so they are not what
 * gets published.
 *
 * <p>An instance builds the map again and again while the best trajectory grows and changes (the
 * topology's MapBuilding bolt publishes one every map_update_interval). It keeps the grid of the
 * trajectory registered last and copy-on-write snapshots of it every {@value #SNAPSHOT_EVERY}
 * readings, and registers only the readings after the last snapshot the new trajectory still
 * shares; when the new trajectory departs from the old one before every snapshot kept, it starts
 * again from an empty grid. Cell values depend only on the sequence of registrations, so the
 * map equals a fresh build of the whole trajectory, cell for cell.
 */
public final class MapBuilder {

  /** Readings between snapshots. */
  static final int SNAPSHOT_EVERY = 16;
  /**
   * Snapshots kept (covering the last 256 readings): the best trajectory changes only where the
   * particles' histories still differ, mostly recent ones; each snapshot holds a copy of every
   * patch written after it, up to the next one.
   */
  static final int SNAPSHOTS_KEPT = 16;

  private record Registered(LaserReading reading, Pose2D pose) {}

  /** The grid after the first {@code count} registered readings; never written. */
  private record Snapshot(int count, PatchedGrid grid) {}

  private final SlamConfig config;
  private final int snapshotEvery;
  private final PatchIds ids = new PatchIds(0);
  private final List<Registered> registered = new ArrayList<>();
  private final List<Snapshot> snapshots = new ArrayList<>();
  private PatchedGrid grid;
  private long readingsRegistered;

  public MapBuilder(SlamConfig config) {
    this(config, SNAPSHOT_EVERY);
  }

  private MapBuilder(SlamConfig config, int snapshotEvery) {
    this.config = config;
    this.snapshotEvery = snapshotEvery;
    this.grid = emptyGrid();
  }

  /** The map of one trajectory, built from nothing (and without snapshots: nothing follows). */
  public static OccupancyMap build(
      List<Pose2D> poses, List<LaserReading> readings, SlamConfig config) {
    return new MapBuilder(config, Integer.MAX_VALUE).update(poses, readings);
  }

  /**
   * The map of the trajectory ({@code poses[k]} at processed reading {@code readings[k]}).
   * Readings are recognised as registered before by identity, poses by value.
   */
  public OccupancyMap update(List<Pose2D> poses, List<LaserReading> readings) {
    register(poses, readings);
    return grid.render(config.occThresh());
  }

  /** {@link #update} without the rendering: the grid ({@link #grid}) of the trajectory. */
  public void register(List<Pose2D> poses, List<LaserReading> readings) {
    if (poses.size() != readings.size()) {
      throw new IllegalArgumentException(poses.size() + " poses for " + readings.size()
          + " readings");
    }
    int shared = 0;
    int limit = Math.min(poses.size(), registered.size());
    while (shared < limit && registered.get(shared).reading() == readings.get(shared)
        && registered.get(shared).pose().equals(poses.get(shared))) {
      shared++;
    }
    if (shared < registered.size()) {
      rollBack(shared);
    }
    for (int k = registered.size(); k < poses.size(); k++) {
      if (k % snapshotEvery == 0 && k > lastSnapshotCount()) {
        snapshots.add(new Snapshot(k, grid.share()));
        if (snapshots.size() > SNAPSHOTS_KEPT) {
          snapshots.remove(0);
        }
      }
      MapUpdater.registerTraced(grid, new BeamSet(readings.get(k), config), poses.get(k), ids);
      registered.add(new Registered(readings.get(k), poses.get(k)));
      readingsRegistered++;
    }
  }

  /** The grid of the trajectory registered last, to match on: it must not be written. */
  public PatchedGrid grid() {
    return grid;
  }

  /**
   * Readings ray-traced so far over all updates; fresh builds would have traced the sum of the
   * trajectories' lengths.
   */
  public long readingsRegistered() {
    return readingsRegistered;
  }

  /** Back to the latest snapshot within the first {@code count} registered readings. */
  private void rollBack(int count) {
    while (!snapshots.isEmpty() && snapshots.get(snapshots.size() - 1).count() > count) {
      snapshots.remove(snapshots.size() - 1);
    }
    Snapshot base = snapshots.isEmpty() ? null : snapshots.get(snapshots.size() - 1);
    grid = base == null ? emptyGrid() : base.grid().share();
    registered.subList(base == null ? 0 : base.count(), registered.size()).clear();
  }

  private int lastSnapshotCount() {
    return snapshots.isEmpty() ? 0 : snapshots.get(snapshots.size() - 1).count();
  }

  private PatchedGrid emptyGrid() {
    return new PatchedGrid(
        config.delta(), config.xmin(), config.ymin(), config.xmax(), config.ymax());
  }
}
