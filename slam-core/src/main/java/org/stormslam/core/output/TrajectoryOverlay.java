package org.stormslam.core.output;

import java.awt.BasicStroke;
import java.awt.Color;
import java.awt.Graphics2D;
import java.awt.RenderingHints;
import java.awt.geom.Path2D;
import java.awt.image.BufferedImage;
import java.io.IOException;
import java.nio.file.Path;
import java.util.List;
import javax.imageio.ImageIO;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.input.MapReader;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.core.map.OccupancyMap;

/**
 * {@code map --draw-trajectory}: redraws an output folder's {@code map.png} in colour with the
 * trajectory of {@code trajectory.tum} over it (blue, a green dot at the start, red at the end).
 * {@code map.pgm} and {@code map.yaml} stay as they are, for map_server and nav2.
 */
public final class TrajectoryOverlay {

  private TrajectoryOverlay() {}

  public static void draw(Path dir) throws IOException {
    OccupancyMap map = MapReader.readPgm(dir.resolve("map.yaml"));
    List<StampedPose> poses = TrajectoryReader.readTum(dir.resolve("trajectory.tum"));
    Path png = dir.resolve("map.png");
    BufferedImage grey = ImageIO.read(png.toFile());
    if (grey == null || grey.getWidth() != map.width() || grey.getHeight() != map.height()) {
      throw new IOException(png + " is not the picture of " + dir.resolve("map.pgm"));
    }
    BufferedImage image =
        new BufferedImage(map.width(), map.height(), BufferedImage.TYPE_INT_RGB);
    Graphics2D g = image.createGraphics();
    try {
      g.drawImage(grey, 0, 0, null);
      g.setRenderingHint(RenderingHints.KEY_ANTIALIASING, RenderingHints.VALUE_ANTIALIAS_ON);
      Path2D path = new Path2D.Double();
      for (int i = 0; i < poses.size(); i++) {
        double x = column(map, poses.get(i));
        double y = row(map, poses.get(i));
        if (i == 0) {
          path.moveTo(x, y);
        } else {
          path.lineTo(x, y);
        }
      }
      g.setColor(new Color(30, 90, 230));
      g.setStroke(new BasicStroke(2f));
      g.draw(path);
      if (!poses.isEmpty()) {
        dot(g, map, poses.get(0), new Color(20, 170, 20));
        dot(g, map, poses.get(poses.size() - 1), new Color(220, 30, 30));
      }
    } finally {
      g.dispose();
    }
    if (!ImageIO.write(image, "png", png.toFile())) {
      throw new IOException(png + ": no PNG writer in this Java runtime");
    }
  }

  /** Image column of a pose: the map's cells, first image row = highest y. */
  private static double column(OccupancyMap map, StampedPose p) {
    return (p.pose().x() - map.originX()) / map.resolution();
  }

  private static double row(OccupancyMap map, StampedPose p) {
    return map.height() - (p.pose().y() - map.originY()) / map.resolution();
  }

  private static void dot(Graphics2D g, OccupancyMap map, StampedPose p, Color colour) {
    g.setColor(colour);
    g.fillOval((int) column(map, p) - 5, (int) row(map, p) - 5, 10, 10);
  }
}
