package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;

import java.awt.image.BufferedImage;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import java.util.List;
import javax.imageio.ImageIO;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.map.OccupancyMap;

class TrajectoryOverlayTest {

  @TempDir Path dir;

  /** A free 100 × 50 map of 0.1 m cells with its lower-left corner at (−2, −1). */
  private void writeRun(List<StampedPose> trajectory) throws IOException {
    byte[] cells = new byte[100 * 50];
    Arrays.fill(cells, OccupancyMap.FREE);
    MapWriter.write(new OccupancyMap(100, 50, 0.1, -2, -1, cells), dir, "map");
    TrajectoryWriter.writeTum(trajectory, dir.resolve("trajectory.tum"));
  }

  @Test
  void theTrajectoryIsDrawnWhereItLiesAndThePgmStaysAsItWas() throws Exception {
    writeRun(List.of(new StampedPose(0, new Pose2D(0, 0, 0)), new StampedPose(1, new Pose2D(5, 0, 0))));
    byte[] pgm = Files.readAllBytes(dir.resolve("map.pgm"));
    TrajectoryOverlay.draw(dir);
    BufferedImage png = ImageIO.read(dir.resolve("map.png").toFile());
    assertEquals(100, png.getWidth());
    // (2.5, 0) m is column 45, row 50 − 10 = 40 from the top: on the blue line
    int rgb = png.getRGB(45, 40);
    assertEquals(0x1E5AE6, rgb & 0xFFFFFF, Integer.toHexString(rgb));
    // far from the line: the map's free grey
    assertEquals(0xFEFEFE, png.getRGB(45, 5) & 0xFFFFFF);
    assertArrayEquals(pgm, Files.readAllBytes(dir.resolve("map.pgm")));
  }

  @Test
  void aFolderWithoutAMapIsAnError() {
    assertThrows(IOException.class, () -> TrajectoryOverlay.draw(dir));
  }
}
