package org.stormslam.core.input;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.List;
import java.util.Map;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;
import org.stormslam.core.input.LogReaders.Format;
import org.yaml.snakeyaml.Yaml;

/**
 * The shared format-recognition vectors ({@code testdata/readers/formats.json}), which the
 * gateway's {@code inputs.input_kind} passes too: each input is recognised as the listed
 * format, or fails with a message that starts {@code file[:line]: reason}.
 */
class SharedFormatVectorsTest {

  private static final Map<String, Format> KINDS = Map.of("bag", Format.BAG, "wire", Format.WIRE,
      "carmen", Format.CARMEN, "simbad", Format.SIMBAD_CSV);

  @SuppressWarnings("unchecked")
  @TestFactory
  Stream<DynamicTest> formats() throws IOException {
    Path dir = SharedReaderVectorsTest.VECTORS;
    Map<String, Object> manifest = new Yaml().load(Files.readString(dir.resolve("formats.json")));
    return ((List<Map<String, Object>>) manifest.get("formats")).stream().map(v -> {
      Path input = dir.resolve((String) v.get("input"));
      return DynamicTest.dynamicTest(input.getFileName() + ": " + v.get("description"), () -> {
        if (v.containsKey("format")) {
          assertEquals(KINDS.get((String) v.get("format")), LogReaders.detect(input));
        } else {
          String where = v.containsKey("error_line") ? input + ":" + v.get("error_line") : input.toString();
          String message = assertThrows(LogFormatException.class, () -> LogReaders.detect(input))
              .getMessage();
          assertTrue(message.startsWith(where + ": " + v.get("error")), message);
        }
      });
    });
  }
}
