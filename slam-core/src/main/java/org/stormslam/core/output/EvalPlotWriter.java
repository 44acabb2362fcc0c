package org.stormslam.core.output;

import java.awt.BasicStroke;
import java.awt.Color;
import java.awt.Font;
import java.awt.Graphics2D;
import java.awt.RenderingHints;
import java.awt.geom.Line2D;
import java.awt.geom.Path2D;
import java.awt.image.BufferedImage;
import java.io.IOException;
import java.nio.file.Path;
import java.util.List;
import java.util.Locale;
import javax.imageio.ImageIO;
import org.stormslam.core.eval.RelationError;
import org.stormslam.core.geometry.StampedPose;

/**
 * The picture of {@code eval --plot}: on the left the trajectory, with every relation whose
 * translational error exceeds {@link #BAD_METRES} drawn as a red chord between its two poses
 * (a failed loop closure shows as a fan of red chords); on the right the translational error of
 * each relation over the time of its second stamp, log scale, the same ones in red.
 */
public final class EvalPlotWriter {

  /** Relations this far off (m) are drawn in red: well above the good runs' ~0.05 m mean. */
  public static final double BAD_METRES = 0.2;
  static final int WIDTH = 1600;
  static final int HEIGHT = 800;
  private static final int MARGIN = 50;
  private static final Color BAD = new Color(220, 30, 30);
  private static final Color GOOD = new Color(40, 110, 220);

  private EvalPlotWriter() {}

  public static void write(List<StampedPose> trajectory, List<RelationError> errors, String title,
      Path png) throws IOException {
    BufferedImage image = new BufferedImage(WIDTH, HEIGHT, BufferedImage.TYPE_INT_RGB);
    Graphics2D g = image.createGraphics();
    try {
      g.setRenderingHint(RenderingHints.KEY_ANTIALIASING, RenderingHints.VALUE_ANTIALIAS_ON);
      g.setColor(Color.WHITE);
      g.fillRect(0, 0, WIDTH, HEIGHT);
      g.setFont(new Font(Font.SANS_SERIF, Font.PLAIN, 14));
      g.setColor(Color.BLACK);
      g.drawString(title, MARGIN, 25);
      drawTrajectory(g, trajectory, errors, 0, 0, WIDTH / 2, HEIGHT);
      drawErrors(g, errors, WIDTH / 2, 0, WIDTH / 2, HEIGHT);
    } finally {
      g.dispose();
    }
    if (!ImageIO.write(image, "png", png.toFile())) {
      throw new IOException("no PNG writer");
    }
  }

  private static void drawTrajectory(Graphics2D g, List<StampedPose> trajectory,
      List<RelationError> errors, int x0, int y0, int w, int h) {
    double minX = Double.POSITIVE_INFINITY;
    double maxX = Double.NEGATIVE_INFINITY;
    double minY = Double.POSITIVE_INFINITY;
    double maxY = Double.NEGATIVE_INFINITY;
    for (StampedPose p : trajectory) {
      minX = Math.min(minX, p.pose().x());
      maxX = Math.max(maxX, p.pose().x());
      minY = Math.min(minY, p.pose().y());
      maxY = Math.max(maxY, p.pose().y());
    }
    double scale = Math.min((w - 2.0 * MARGIN) / Math.max(maxX - minX, 1e-9),
        (h - 2.0 * MARGIN) / Math.max(maxY - minY, 1e-9));
    double left = x0 + MARGIN;
    double bottom = y0 + h - MARGIN;
    double fMinX = minX;
    double fMinY = minY;
    java.util.function.DoubleUnaryOperator px = x -> left + (x - fMinX) * scale;
    java.util.function.DoubleUnaryOperator py = y -> bottom - (y - fMinY) * scale;
    Path2D path = new Path2D.Double();
    for (int i = 0; i < trajectory.size(); i++) {
      double x = px.applyAsDouble(trajectory.get(i).pose().x());
      double y = py.applyAsDouble(trajectory.get(i).pose().y());
      if (i == 0) {
        path.moveTo(x, y);
      } else {
        path.lineTo(x, y);
      }
    }
    g.setColor(Color.DARK_GRAY);
    g.setStroke(new BasicStroke(1.2f));
    g.draw(path);
    g.setColor(BAD);
    g.setStroke(new BasicStroke(1f));
    for (RelationError e : errors) {
      if (e.translation() > BAD_METRES) {
        g.draw(new Line2D.Double(px.applyAsDouble(e.from().x()), py.applyAsDouble(e.from().y()),
            px.applyAsDouble(e.to().x()), py.applyAsDouble(e.to().y())));
      }
    }
    g.setColor(Color.BLACK);
    g.drawString(String.format(Locale.ROOT, "trajectory (%.0f m × %.0f m); red: relations off by"
        + " more than %.1f m", maxX - minX, maxY - minY, BAD_METRES), x0 + MARGIN, y0 + 45);
  }

  private static void drawErrors(Graphics2D g, List<RelationError> errors, int x0, int y0, int w,
      int h) {
    double tMin = Double.POSITIVE_INFINITY;
    double tMax = Double.NEGATIVE_INFINITY;
    for (RelationError e : errors) {
      tMin = Math.min(tMin, e.relation().t2());
      tMax = Math.max(tMax, e.relation().t2());
    }
    double lo = -3;  // log10 of 1 mm
    double hi = 1;   // log10 of 10 m
    double left = x0 + 1.5 * MARGIN;
    double right = x0 + w - MARGIN / 2.0;
    double top = y0 + 2.0 * MARGIN;
    double bottom = y0 + h - MARGIN;
    g.setColor(Color.LIGHT_GRAY);
    String[] labels = {"1 mm", "1 cm", "10 cm", "1 m", "10 m"};
    for (int d = (int) lo; d <= hi; d++) {
      double y = bottom - (d - lo) / (hi - lo) * (bottom - top);
      g.setColor(Color.LIGHT_GRAY);
      g.draw(new Line2D.Double(left, y, right, y));
      g.setColor(Color.DARK_GRAY);
      g.drawString(labels[d - (int) lo], (float) (left - 1.4 * MARGIN), (float) y + 4);
    }
    double span = Math.max(tMax - tMin, 1e-9);
    int bad = 0;
    for (RelationError e : errors) {
      double v = Math.log10(Math.max(e.translation(), 1e-3));
      double x = left + (e.relation().t2() - tMin) / span * (right - left);
      double y = bottom - (Math.min(v, hi) - lo) / (hi - lo) * (bottom - top);
      boolean isBad = e.translation() > BAD_METRES;
      bad += isBad ? 1 : 0;
      g.setColor(isBad ? BAD : GOOD);
      int r = isBad ? 3 : 2;
      g.fillOval((int) x - r, (int) y - r, 2 * r, 2 * r);
    }
    g.setColor(Color.BLACK);
    g.drawString(String.format(Locale.ROOT, "translational error per relation over time"
        + " (t2, %.0f … %.0f s): %d relations, %d above %.1f m", tMin, tMax, errors.size(), bad,
        BAD_METRES), (float) left, y0 + 45);
  }
}
