package org.stormslam.core.map;

import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.BeamSet;

/**
 * Registers a reading into a grid from a pose, in one of the two ways GMapping does.
 *
 * <p>{@link #registerHits} is the particles' map update: only the endpoint cells of hit beams
 * change (a visit, a hit, the hit point into the mean), as in the reference, where particle maps
 * are built without ray tracing. We measured full ray tracing in particle maps as well: on ACES
 * it was slower and less accurate (grazing beams erode thin walls below the fullness
 * threshold), so the particles keep the reference's choice.
 *
 * <p>{@link #registerTraced} is the published map's update: every cell a traced beam crosses
 * gets a visit (Bresenham, excluding the last cell), then the endpoint of a hit is registered;
 * beams cut at maxUrange (including "no return" beams) clear free space and hit nothing.
 */
public final class MapUpdater {

  private MapUpdater() {}

  /** The particle map update: endpoints of hit beams only. */
  public static void registerHits(PatchedGrid grid, BeamSet beams, Pose2D pose, PatchIds ids) {
    double c = Math.cos(pose.theta());
    double s = Math.sin(pose.theta());
    for (int b = 0, n = beams.tracedBeams(); b < n; b++) {
      if (beams.endIsHit(b)) {
        double ex = pose.x() + c * beams.endX(b) - s * beams.endY(b);
        double ey = pose.y() + s * beams.endX(b) + c * beams.endY(b);
        grid.addHit(grid.cellOf(ex), grid.cellOf(ey), ex, ey, ids);
      }
    }
  }

  /** The published map update: free space along every traced beam, then its hit. */
  public static void registerTraced(PatchedGrid grid, BeamSet beams, Pose2D pose, PatchIds ids) {
    double c = Math.cos(pose.theta());
    double s = Math.sin(pose.theta());
    double ox = pose.x() + c * beams.originX() - s * beams.originY();
    double oy = pose.y() + s * beams.originX() + c * beams.originY();
    int i0 = grid.cellOf(ox);
    int j0 = grid.cellOf(oy);
    for (int b = 0, n = beams.tracedBeams(); b < n; b++) {
      double ex = pose.x() + c * beams.endX(b) - s * beams.endY(b);
      double ey = pose.y() + s * beams.endX(b) + c * beams.endY(b);
      int i1 = grid.cellOf(ex);
      int j1 = grid.cellOf(ey);
      traceFree(grid, i0, j0, i1, j1, ids);
      if (beams.endIsHit(b)) {
        grid.addHit(i1, j1, ex, ey, ids);
      }
    }
  }

  /**
   * Visits the cells of the Bresenham line from (i0, j0) up to but excluding (i1, j1), looking
   * a patch up only when the line enters it.
   */
  private static void traceFree(PatchedGrid grid, int i0, int j0, int i1, int j1, PatchIds ids) {
    int di = Math.abs(i1 - i0);
    int dj = Math.abs(j1 - j0);
    int si = i0 < i1 ? 1 : -1;
    int sj = j0 < j1 ? 1 : -1;
    int err = di - dj;
    int i = i0;
    int j = j0;
    Patch patch = null;
    int pi = 0;
    int pj = 0;
    while (i != i1 || j != j1) {
      if (patch == null || (i >> Patch.BITS) != pi || (j >> Patch.BITS) != pj) {
        patch = grid.patchForWrite(i, j, ids);
        pi = i >> Patch.BITS;
        pj = j >> Patch.BITS;
      }
      patch.addVisit(Patch.cellIndex(i, j));
      int e2 = 2 * err;
      if (e2 > -dj) {
        err -= dj;
        i += si;
      }
      if (e2 < di) {
        err += di;
        j += sj;
      }
    }
  }
}
