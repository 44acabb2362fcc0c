package org.stormslam.core.input;

import java.io.IOException;
import java.io.Reader;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Map;
import org.stormslam.core.map.OccupancyMap;
import org.yaml.snakeyaml.LoaderOptions;
import org.yaml.snakeyaml.Yaml;
import org.yaml.snakeyaml.constructor.SafeConstructor;
import org.yaml.snakeyaml.error.YAMLException;

/**
 * Loads a map saved in the ROS map_server format (a YAML file naming a binary PGM image), with
 * map_server's trinary rule: p = (255 − grey)/255 (or grey/255 when {@code negate: 1}); p >
 * occupied_thresh is occupied, p < free_thresh free, anything else unknown. Only what
 * {@link MapWriter} writes is supported: {@code mode: trinary}, 8-bit P5, zero origin yaw.
 */
public final class MapReader {

  private MapReader() {}

  public static OccupancyMap readPgm(Path yaml) throws IOException {
    Map<?, ?> meta = metadata(yaml);
    Object mode = meta.get("mode");
    if (mode != null && !"trinary".equals(mode)) {
      throw new LogFormatException(yaml, "mode: only trinary maps are supported, not " + mode);
    }
    double resolution = number(yaml, meta, "resolution");
    double occupiedThresh = number(yaml, meta, "occupied_thresh");
    double freeThresh = number(yaml, meta, "free_thresh");
    boolean negate = meta.containsKey("negate") && number(yaml, meta, "negate") != 0;
    if (!(meta.get("origin") instanceof List<?> origin) || origin.size() != 3
        || !origin.stream().allMatch(Number.class::isInstance)) {
      throw new LogFormatException(yaml, "origin: expected [x, y, yaw]");
    }
    if (((Number) origin.get(2)).doubleValue() != 0) {
      throw new LogFormatException(yaml, "origin: a rotated map (yaw != 0) is not supported");
    }
    if (!(meta.get("image") instanceof String image)) {
      throw new LogFormatException(yaml, "image: expected the image file name");
    }
    Path pgmFile = yaml.resolveSibling(image);
    Pgm pgm = Pgm.read(pgmFile);
    byte[] cells = new byte[pgm.width() * pgm.height()];
    for (int row = 0; row < pgm.height(); row++) {
      int j = pgm.height() - 1 - row;
      for (int i = 0; i < pgm.width(); i++) {
        int grey = pgm.pixels()[row * pgm.width() + i] & 0xff;
        double p = negate ? grey / 255.0 : (255 - grey) / 255.0;
        cells[j * pgm.width() + i] = p > occupiedThresh ? OccupancyMap.OCCUPIED
            : (p < freeThresh ? OccupancyMap.FREE : OccupancyMap.UNKNOWN);
      }
    }
    try {
      return new OccupancyMap(pgm.width(), pgm.height(), resolution,
          ((Number) origin.get(0)).doubleValue(), ((Number) origin.get(1)).doubleValue(), cells);
    } catch (IllegalArgumentException e) {
      throw new LogFormatException(yaml, e.getMessage());
    }
  }

  private static Map<?, ?> metadata(Path yaml) throws IOException {
    Object document;
    try (Reader in = Files.newBufferedReader(yaml, StandardCharsets.UTF_8)) {
      document = new Yaml(new SafeConstructor(new LoaderOptions())).load(in);
    } catch (YAMLException e) {
      throw new LogFormatException(yaml, "not valid YAML: " + e.getMessage());
    }
    if (!(document instanceof Map<?, ?> map)) {
      throw new LogFormatException(yaml, "expected a map description (image, resolution, ...)");
    }
    return map;
  }

  private static double number(Path yaml, Map<?, ?> meta, String key) throws LogFormatException {
    if (meta.get(key) instanceof Number n) {
      return n.doubleValue();
    }
    throw new LogFormatException(yaml, key + ": expected a number, got " + meta.get(key));
  }

  /** A binary (P5) 8-bit PGM image, top row first. */
  private record Pgm(int width, int height, byte[] pixels) {

    static Pgm read(Path file) throws IOException {
      byte[] bytes = Files.readAllBytes(file);
      int[] pos = {0};
      String magic = token(bytes, pos);
      if (!magic.equals("P5")) {
        throw new LogFormatException(file, "not a binary PGM (P5) image");
      }
      int width = headerInt(file, bytes, pos, "width");
      int height = headerInt(file, bytes, pos, "height");
      int maxval = headerInt(file, bytes, pos, "maxval");
      if (maxval != 255) {
        throw new LogFormatException(file, "only 8-bit PGM (maxval 255) is supported");
      }
      int start = pos[0] + 1;
      long expected = (long) width * height;
      if (bytes.length - (long) start != expected) {
        throw new LogFormatException(file, "expected " + expected + " pixels after the header, "
            + "found " + Math.max(0, bytes.length - start));
      }
      byte[] pixels = new byte[(int) expected];
      System.arraycopy(bytes, start, pixels, 0, pixels.length);
      return new Pgm(width, height, pixels);
    }

    private static int headerInt(Path file, byte[] bytes, int[] pos, String what)
        throws LogFormatException {
      String t = token(bytes, pos);
      try {
        int v = Integer.parseInt(t);
        if (v > 0) {
          return v;
        }
      } catch (NumberFormatException e) {
        // reported below
      }
      throw new LogFormatException(file, "PGM header: bad " + what + " '" + t + "'");
    }

    /**
     * The next blank-separated header token from {@code pos[0]}, skipping {@code #} comments;
     * leaves {@code pos[0]} on the blank that ends it.
     */
    private static String token(byte[] b, int[] pos) {
      int i = pos[0];
      while (i < b.length && (Character.isWhitespace(b[i]) || b[i] == '#')) {
        if (b[i] == '#') {
          while (i < b.length && b[i] != '\n') {
            i++;
          }
        } else {
          i++;
        }
      }
      int start = i;
      while (i < b.length && !Character.isWhitespace(b[i]) && b[i] != '#') {
        i++;
      }
      pos[0] = i;
      return new String(b, start, i - start, StandardCharsets.US_ASCII);
    }
  }
}
