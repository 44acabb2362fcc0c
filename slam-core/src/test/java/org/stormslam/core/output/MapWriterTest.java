package org.stormslam.core.output;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.awt.image.BufferedImage;
import java.io.IOException;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import javax.imageio.ImageIO;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.input.LogFormatException;
import org.stormslam.core.input.MapReader;
import org.stormslam.core.map.OccupancyMap;

class MapWriterTest {

  private static final byte O = OccupancyMap.OCCUPIED;
  private static final byte F = OccupancyMap.FREE;
  private static final byte U = OccupancyMap.UNKNOWN;

  /** 3 wide, 2 high; bottom row (j = 0) first, as in OccupancyGrid. */
  private static final OccupancyMap MAP =
      new OccupancyMap(3, 2, 0.05, -1.5, 2.25, new byte[] {O, F, U, F, F, O});

  @TempDir Path dir;

  @Test
  void pgmIsBinaryTrinaryWithTheTopRowFirst() throws IOException {
    MapWriter.write(MAP, dir, "m");
    byte[] pgm = Files.readAllBytes(dir.resolve("m.pgm"));
    byte[] header = "P5\n3 2\n255\n".getBytes(StandardCharsets.US_ASCII);
    assertArrayEquals(header, Arrays.copyOf(pgm, header.length));
    assertArrayEquals(new byte[] {(byte) 254, (byte) 254, 0, 0, (byte) 254, (byte) 205},
        Arrays.copyOfRange(pgm, header.length, pgm.length));
  }

  @Test
  void yamlDescribesResolutionOriginAndThresholds() throws IOException {
    MapWriter.write(MAP, dir, "m");
    assertEquals("""
        image: m.pgm
        mode: trinary
        resolution: 0.05
        origin: [-1.5, 2.25, 0.0]
        negate: 0
        occupied_thresh: 0.65
        free_thresh: 0.196
        """, Files.readString(dir.resolve("m.yaml")));
  }

  @Test
  void pngHasTheSameGreyLevels() throws IOException {
    MapWriter.write(MAP, dir, "m");
    BufferedImage png = ImageIO.read(dir.resolve("m.png").toFile());
    assertEquals(3, png.getWidth());
    assertEquals(2, png.getHeight());
    assertEquals(254, png.getRaster().getSample(0, 0, 0));
    assertEquals(0, png.getRaster().getSample(2, 0, 0));
    assertEquals(205, png.getRaster().getSample(2, 1, 0));
  }

  @Test
  void roundTripsThroughMapReader() throws IOException {
    MapWriter.write(MAP, dir.resolve("out"), "m");
    OccupancyMap back = MapReader.readPgm(dir.resolve("out/m.yaml"));
    assertEquals(MAP.width(), back.width());
    assertEquals(MAP.height(), back.height());
    assertEquals(MAP.resolution(), back.resolution());
    assertEquals(MAP.originX(), back.originX());
    assertEquals(MAP.originY(), back.originY());
    assertArrayEquals(MAP.cells(), back.cells());
  }

  @Test
  void intermediateValuesFollowTheWrittenThresholds() {
    assertEquals(0, MapWriter.grey((byte) 66));
    assertEquals(205, MapWriter.grey((byte) 65));
    assertEquals(205, MapWriter.grey((byte) 20));
    assertEquals(254, MapWriter.grey((byte) 19));
    assertEquals(205, MapWriter.grey((byte) -7));
  }

  @Test
  void badNamesAndEmptyMapsAreRefused() {
    assertThrows(IllegalArgumentException.class, () -> MapWriter.write(MAP, dir, "a/b"));
    assertThrows(IllegalArgumentException.class, () -> MapWriter.write(MAP, dir, "x: y"));
    assertThrows(IllegalArgumentException.class,
        () -> MapWriter.write(new OccupancyMap(0, 0, 1, 0, 0, new byte[0]), dir, "e"));
  }

  @Test
  void readerExplainsWhatIsWrong() throws IOException {
    MapWriter.write(MAP, dir, "m");
    Path yaml = dir.resolve("m.yaml");
    Files.writeString(yaml, Files.readString(yaml).replace("0.0]", "0.5]"));
    assertTrue(assertThrows(LogFormatException.class, () -> MapReader.readPgm(yaml))
        .getMessage().endsWith("origin: a rotated map (yaw != 0) is not supported"));
    Files.writeString(yaml, Files.readString(yaml).replace("0.5]", "0.0]"));
    Files.write(dir.resolve("m.pgm"), "P5\n3 2\n255\nab".getBytes(StandardCharsets.US_ASCII));
    assertTrue(assertThrows(LogFormatException.class, () -> MapReader.readPgm(yaml))
        .getMessage().endsWith("expected 6 pixels after the header, found 2"));
  }

  @Test
  void pgmHeaderCommentsAreSkipped() throws IOException {
    MapWriter.write(MAP, dir, "m");
    byte[] pgm = Files.readAllBytes(dir.resolve("m.pgm"));
    byte[] body = Arrays.copyOfRange(pgm, "P5\n3 2\n255\n".length(), pgm.length);
    byte[] header = "P5\n# by hand\n3 2 # size\n255\n".getBytes(StandardCharsets.US_ASCII);
    byte[] commented = Arrays.copyOf(header, header.length + body.length);
    System.arraycopy(body, 0, commented, header.length, body.length);
    Files.write(dir.resolve("m.pgm"), commented);
    assertArrayEquals(MAP.cells(), MapReader.readPgm(dir.resolve("m.yaml")).cells());
  }
}
