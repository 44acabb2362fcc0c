package org.stormslam.core.config;

import static org.junit.jupiter.api.Assertions.assertDoesNotThrow;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.io.IOException;
import java.nio.file.DirectoryStream;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.junit.jupiter.api.io.TempDir;
import org.stormslam.core.testing.TestData;

class SlamConfigLoaderTest {

  @TempDir Path dir;

  private Path yaml(String text) {
    return TestData.write(dir, "my.yaml", text);
  }

  private String errorOf(String text) {
    return assertThrows(ConfigException.class, () -> SlamConfigLoader.load(yaml(text)))
        .getMessage();
  }

  private static Path configDir() {
    return TestData.repoRoot().resolve("config");
  }

  @Test
  void everyShippedConfigLoads() throws IOException {
    List<Path> files = new ArrayList<>();
    try (DirectoryStream<Path> ds = Files.newDirectoryStream(configDir(), "*.yaml")) {
      ds.forEach(files::add);
    }
    assertTrue(files.size() >= 3, "config/ holds the shipped configurations: " + files);
    for (Path f : files) {
      assertDoesNotThrow(() -> SlamConfigLoader.load(f), f.toString());
    }
  }

  @Test
  void rosDefaultsFileListsEveryParameterAtItsDefault() throws IOException {
    Path file = configDir().resolve("ros-defaults.yaml");
    String text = Files.readString(file);
    for (Parameter p : Parameter.values()) {
      assertTrue(text.contains("\n" + p.name() + ":"), p.name() + " missing");
    }
    assertEquals(SlamConfig.defaults(), SlamConfigLoader.load(file));
  }

  @Test
  void paperAcesConfigHasThePapersValues() {
    SlamConfig c = SlamConfigLoader.load(configDir().resolve("paper-aces.yaml"));
    assertEquals(100, c.particles());
    assertEquals(140, c.maxScoreEvaluations());
    assertEquals(-40, c.xmin());
    assertEquals(40, c.ymax());
    assertEquals(0.5, c.linearUpdate());
    assertEquals(0.25, c.angularUpdate());
  }

  @Test
  void valuesOverrideTheDefaults() {
    SlamConfig c = SlamConfigLoader.load(yaml("particles: 7\nsigma: 0.1\nmaxRange: 20\n"));
    assertEquals(SlamConfig.defaults().with(Parameter.particles, 7).with(Parameter.sigma, 0.1)
        .with(Parameter.maxRange, 20), c);
  }

  @Test
  void emptyFileMeansDefaults() {
    assertEquals(SlamConfig.defaults(), SlamConfigLoader.load(yaml("# nothing\n")));
  }

  @Test
  void nullRangeMeansFromTheLaser() {
    SlamConfig base = SlamConfig.defaults().with(Parameter.maxRange, 20);
    Map<String, Object> values = new java.util.HashMap<>();
    values.put("maxRange", null);
    assertTrue(Double.isNaN(
        SlamConfigLoader.apply(base, values, "test").get(Parameter.maxRange)));
  }

  @Test
  void applyReportsTheSourceItWasGiven() {
    String msg = assertThrows(ConfigException.class, () -> SlamConfigLoader.apply(
        SlamConfig.defaults(), Map.of("particles", "30"), "command line")).getMessage();
    assertEquals("command line: particles: expected a number, got '30' (text)", msg);
  }

  @Test
  void unknownKeyNamesFileAndKeyAndSuggestsTheClosestName() {
    assertEquals(dir.resolve("my.yaml") + ": partcles: unknown parameter; did you mean "
        + "'particles'?", errorOf("partcles: 30\n"));
    assertTrue(errorOf("LinearUpdate: 1\n").endsWith("did you mean 'linearUpdate'?"));
  }

  @Test
  void gmappingKeysWithoutEffectMustBeRemoved() {
    for (String key : List.of("llsamplestep", "lasamplestep", "transform_publish_period", "throttle_scans", "base_frame", "odom_frame", "map_frame")) {
      String msg = errorOf(key + ": 1\n");
      assertTrue(msg.startsWith(dir.resolve("my.yaml") + ": " + key + ": "), msg);
      assertTrue(msg.contains("has no effect") && msg.endsWith("remove it"), msg);
    }
  }

  @Test
  void wrongTypeNamesTheKey() {
    assertEquals(dir.resolve("my.yaml") + ": particles: expected a number, got 'many' (text)",
        errorOf("particles: many\n"));
    assertTrue(errorOf("sigma: true\n").endsWith("sigma: expected a number, got 'true' (boolean)"));
    assertTrue(errorOf("sigma:\n").endsWith("sigma: expected a number, got null"),
        "null is only for maxRange and maxUrange");
    assertTrue(errorOf("sigma: [1, 2]\n").contains("(list)"));
  }

  @Test
  void outOfRangeOrFractionalValuesNameTheKey() {
    assertTrue(errorOf("particles: 0\n").startsWith(dir.resolve("my.yaml") + ": particles: "));
    assertTrue(errorOf("particles: 2.5\n").endsWith("particles: 2.5 is not a whole number"));
    assertTrue(errorOf("resampleThreshold: 1.5\n").contains("resampleThreshold: 1.5 is outside"));
  }

  @Test
  void inconsistentValuesAreCaughtAfterAllAreApplied() {
    assertDoesNotThrow(() -> SlamConfigLoader.load(yaml("xmin: 150\nxmax: 200\n")));
    assertTrue(errorOf("xmin: 10\nxmax: 5\n").contains(": xmin/xmax, ymin/ymax: "));
  }

  @Test
  void duplicateKeysAndBrokenYamlAreErrors() {
    assertTrue(errorOf("particles: 1\nparticles: 2\n").contains("not valid YAML"));
    assertTrue(errorOf("particles: [1\n").startsWith(dir.resolve("my.yaml") + ": not valid YAML"));
    assertTrue(errorOf("- 1\n- 2\n").endsWith("expected a mapping of parameter names to values"));
    // YAML 1.1 reads "._" as a float that is none (a fuzzing finding): refused, not thrown
    assertTrue(errorOf("particles: ._\n").startsWith(dir.resolve("my.yaml")
        + ": not valid YAML: a value that looks like a number is none"));
  }

  @Test
  void yamlTagsCannotConstructObjects() {
    assertTrue(errorOf("particles: !!java.io.File [x]\n").contains("not valid YAML"));
  }

  @Test
  void missingFileIsAConfigException() {
    Path missing = dir.resolve("none.yaml");
    assertTrue(assertThrows(ConfigException.class, () -> SlamConfigLoader.load(missing))
        .getMessage().startsWith(missing + ": cannot read"));
  }

  @Test
  void editDistanceCountsSingleCharacterEdits() {
    assertEquals(0, SlamConfigLoader.editDistance("srr", "srr"));
    assertEquals(1, SlamConfigLoader.editDistance("srr", "str"));
    assertEquals(3, SlamConfigLoader.editDistance("", "abc"));
    assertEquals(3, SlamConfigLoader.editDistance("kitten", "sitting"));
    assertEquals(Parameter.lstep, SlamConfigLoader.closest("lstepp"));
  }
}
