package org.stormslam.core.map;

/**
 * A rendered occupancy grid in ROS {@code nav_msgs/OccupancyGrid} conventions: cell (i, j) is
 * {@code cells[j * width + i]}, row 0 at the bottom (lowest y), values {@link #UNKNOWN},
 * {@link #FREE} or {@link #OCCUPIED}. {@code originX, originY} is the world position of the
 * lower-left corner of cell (0, 0).
 */
public record OccupancyMap(
    int width, int height, double resolution, double originX, double originY, byte[] cells) {

  public static final byte UNKNOWN = -1;
  public static final byte FREE = 0;
  public static final byte OCCUPIED = 100;

  public OccupancyMap {
    if (width < 0 || height < 0 || (long) width * height != cells.length) {
      throw new IllegalArgumentException(
          "map " + width + "x" + height + " does not hold " + cells.length + " cells");
    }
    if (!(resolution > 0)) {
      throw new IllegalArgumentException("resolution must be positive: " + resolution);
    }
  }

  public byte cell(int i, int j) {
    return cells[j * width + i];
  }
}
