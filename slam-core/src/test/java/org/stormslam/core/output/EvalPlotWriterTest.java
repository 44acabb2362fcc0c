package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.awt.image.BufferedImage;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import javax.imageio.ImageIO;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.eval.Relation;
import org.stormslam.core.eval.RelationError;
import org.stormslam.core.eval.RelationsMetric;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;

class EvalPlotWriterTest {

  @TempDir Path dir;

  /** A straight run along x, one pose a second, 1 m apart. */
  private static List<StampedPose> straight() {
    List<StampedPose> poses = new ArrayList<>();
    for (int t = 0; t <= 20; t++) {
      poses.add(new StampedPose(t, new Pose2D(t, 0, 0)));
    }
    return poses;
  }

  private static boolean hasRed(BufferedImage image) {
    for (int y = 0; y < image.getHeight(); y++) {
      for (int x = 0; x < image.getWidth(); x++) {
        int rgb = image.getRGB(x, y);
        int r = (rgb >> 16) & 0xFF;
        int g = (rgb >> 8) & 0xFF;
        int b = rgb & 0xFF;
        if (r > 180 && g < 80 && b < 80) {
          return true;
        }
      }
    }
    return false;
  }

  private BufferedImage plot(List<Relation> relations) throws Exception {
    List<StampedPose> poses = straight();
    List<RelationError> errors = RelationsMetric.errors(poses, relations, 1e-3);
    Path png = dir.resolve("plot.png");
    EvalPlotWriter.write(poses, errors, "test", png);
    return ImageIO.read(png.toFile());
  }

  @Test
  void relationsThatHoldAreDrawnInBlueOnly() throws Exception {
    BufferedImage image = plot(List.of(new Relation(1, 2, new Pose2D(1, 0, 0)),
        new Relation(3, 9, new Pose2D(6.05, 0, 0))));
    assertEquals(EvalPlotWriter.WIDTH, image.getWidth());
    assertFalse(hasRed(image));
  }

  @Test
  void aRelationFarOffStandsOutInRed() throws Exception {
    // the trajectory says 10 m from t = 5 to t = 15; the ground truth says 9.5 m
    assertTrue(hasRed(plot(List.of(new Relation(1, 2, new Pose2D(1, 0, 0)),
        new Relation(5, 15, new Pose2D(9.5, 0, 0))))));
  }
}
