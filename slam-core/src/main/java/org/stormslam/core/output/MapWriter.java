package org.stormslam.core.output;

import java.awt.image.BufferedImage;
import java.awt.image.WritableRaster;
import java.io.BufferedOutputStream;
import java.io.BufferedWriter;
import java.io.IOException;
import java.io.OutputStream;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.regex.Pattern;
import javax.imageio.ImageIO;
import org.stormslam.core.map.OccupancyMap;

/**
 * Saves a map the way ROS {@code map_server}/nav2 {@code map_saver} do, so that their tools load
 * it: {@code base.pgm} (binary P5, trinary grey levels), {@code base.yaml} (resolution, origin,
 * thresholds) and {@code base.png} (the same image, for people).
 *
 * <p>Grey levels: occupied 0, free 254, unknown 205. A cell value v in [0, 100] is occupied
 * when v/100 > {@link #OCCUPIED_THRESH}, free when v/100 < {@link #FREE_THRESH}, else unknown;
 * negative values are unknown. Those are the thresholds written in the YAML, under which
 * map_server reads 0 → occupied, 254 → free and 205 ((255−205)/255 = 0.19608) → unknown. The
 * first image row is the top of the map (highest y); the YAML origin is the lower-left corner of
 * cell (0, 0).
 */
public final class MapWriter {

  public static final int OCCUPIED_GREY = 0;
  public static final int FREE_GREY = 254;
  public static final int UNKNOWN_GREY = 205;
  public static final double OCCUPIED_THRESH = 0.65;
  public static final double FREE_THRESH = 0.196;

  /** Base names are kept to characters that need no quoting in YAML or a shell. */
  private static final Pattern BASE_NAME = Pattern.compile("[A-Za-z0-9._-]+");

  private MapWriter() {}

  /** Writes {@code dir/baseName.pgm}, {@code .yaml} and {@code .png}; creates {@code dir}. */
  public static void write(OccupancyMap map, Path dir, String baseName) throws IOException {
    if (!BASE_NAME.matcher(baseName).matches()) {
      throw new IllegalArgumentException(
          "map base name '" + baseName + "' must be letters, digits, '.', '_' or '-'");
    }
    if (map.width() == 0 || map.height() == 0) {
      throw new IllegalArgumentException("cannot save an empty map");
    }
    Files.createDirectories(dir);
    byte[] pixels = topDownGreys(map);
    writePgm(map, pixels, dir.resolve(baseName + ".pgm"));
    writePng(map, pixels, dir.resolve(baseName + ".png"));
    writeYaml(map, baseName + ".pgm", dir.resolve(baseName + ".yaml"));
  }

  static int grey(byte cell) {
    if (cell < 0) {
      return UNKNOWN_GREY;
    }
    double p = cell / 100.0;
    return p > OCCUPIED_THRESH ? OCCUPIED_GREY : (p < FREE_THRESH ? FREE_GREY : UNKNOWN_GREY);
  }

  private static byte[] topDownGreys(OccupancyMap map) {
    int w = map.width();
    int h = map.height();
    byte[] pixels = new byte[w * h];
    for (int row = 0; row < h; row++) {
      int j = h - 1 - row;
      for (int i = 0; i < w; i++) {
        pixels[row * w + i] = (byte) grey(map.cell(i, j));
      }
    }
    return pixels;
  }

  private static void writePgm(OccupancyMap map, byte[] pixels, Path file) throws IOException {
    String header = "P5\n" + map.width() + " " + map.height() + "\n255\n";
    try (OutputStream out = new BufferedOutputStream(Files.newOutputStream(file))) {
      out.write(header.getBytes(StandardCharsets.US_ASCII));
      out.write(pixels);
    }
  }

  private static void writePng(OccupancyMap map, byte[] pixels, Path file) throws IOException {
    BufferedImage image =
        new BufferedImage(map.width(), map.height(), BufferedImage.TYPE_BYTE_GRAY);
    WritableRaster raster = image.getRaster();
    raster.setDataElements(0, 0, map.width(), map.height(), pixels);
    try (OutputStream out = new BufferedOutputStream(Files.newOutputStream(file))) {
      if (!ImageIO.write(image, "png", out)) {
        throw new IOException(file + ": no PNG writer in this Java runtime");
      }
    }
  }

  private static void writeYaml(OccupancyMap map, String image, Path file) throws IOException {
    try (BufferedWriter out = Files.newBufferedWriter(file, StandardCharsets.UTF_8)) {
      out.write("image: " + image + "\n");
      out.write("mode: trinary\n");
      out.write("resolution: " + Decimal.plain(map.resolution()) + "\n");
      out.write("origin: [" + Decimal.plain(map.originX()) + ", "
          + Decimal.plain(map.originY()) + ", 0.0]\n");
      out.write("negate: 0\n");
      out.write("occupied_thresh: " + OCCUPIED_THRESH + "\n");
      out.write("free_thresh: " + FREE_THRESH + "\n");
    }
  }
}
