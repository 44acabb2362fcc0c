package org.stormslam.core.map;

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
 */
public final class MapBuilder {

  private MapBuilder() {}

  /**
   * @param poses the trajectory's pose at each processed reading
   * @param readings the processed readings, same order
   */
  public static OccupancyMap build(
      List<Pose2D> poses, List<LaserReading> readings, SlamConfig config) {
    if (poses.size() != readings.size()) {
      throw new IllegalArgumentException(poses.size() + " poses for " + readings.size()
          + " readings");
    }
    PatchedGrid grid =
        new PatchedGrid(config.delta(), config.xmin(), config.ymin(), config.xmax(), config.ymax());
    PatchIds ids = new PatchIds(0);
    for (int k = 0; k < poses.size(); k++) {
      MapUpdater.registerTraced(grid, new BeamSet(readings.get(k), config), poses.get(k), ids);
    }
    return grid.render(config.occThresh());
  }
}
