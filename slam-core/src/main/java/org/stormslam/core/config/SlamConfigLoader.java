package org.stormslam.core.config;

import java.io.IOException;
import java.io.Reader;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.LinkedHashMap;
import java.util.Locale;
import java.util.Map;
import java.util.Set;
import org.yaml.snakeyaml.LoaderOptions;
import org.yaml.snakeyaml.Yaml;
import org.yaml.snakeyaml.constructor.SafeConstructor;
import org.yaml.snakeyaml.error.YAMLException;

/**
 * Builds a {@link SlamConfig} from a flat YAML file of {@link Parameter} names, e.g.
 * {@code particles: 100}. Every mistake is an error, never silently ignored: an unknown key
 * (with the closest known name as a hint), a ROS {@code slam_gmapping} key that this algorithm
 * does not use, a duplicated key, a value that is not a number or is out of range.
 * {@code maxRange} and {@code maxUrange} also accept {@code null}: derive from the laser.
 *
 * <p>Only plain YAML data is accepted (SnakeYAML's {@link SafeConstructor}): no tags that
 * construct Java objects.
 */
public final class SlamConfigLoader {

  /** ROS slam_gmapping parameters that have no effect here; keeping them would mislead. */
  private static final Set<String> NO_EFFECT = Set.of("llsamplestep", "lasamplestep",
      "transform_publish_period", "throttle_scans",
      "base_frame", "odom_frame", "map_frame");

  private SlamConfigLoader() {}

  /** The defaults overlaid with the file's values. */
  public static SlamConfig load(Path yaml) {
    String source = yaml.toString();
    Object document;
    try (Reader in = Files.newBufferedReader(yaml, StandardCharsets.UTF_8)) {
      LoaderOptions options = new LoaderOptions();
      options.setAllowDuplicateKeys(false);
      document = new Yaml(new SafeConstructor(options)).load(in);
    } catch (IOException e) {
      throw new ConfigException(source + ": cannot read: " + e, e);
    } catch (YAMLException e) {
      throw new ConfigException(source + ": not valid YAML: " + e.getMessage(), e);
    } catch (NumberFormatException e) {
      // SnakeYAML's YAML 1.1 float pattern takes "._" for a number that Double then refuses
      // (found by fuzzing: tools/fuzz.sh)
      throw new ConfigException(source + ": not valid YAML: a value that looks like a number"
          + " is none: " + e.getMessage(), e);
    }
    if (document == null) {
      return SlamConfig.defaults();
    }
    if (!(document instanceof Map<?, ?> map)) {
      throw new ConfigException(source + ": expected a mapping of parameter names to values");
    }
    Map<String, Object> values = new LinkedHashMap<>();
    for (Map.Entry<?, ?> e : map.entrySet()) {
      if (!(e.getKey() instanceof String key)) {
        throw new ConfigException(source + ": " + e.getKey() + ": keys must be parameter names");
      }
      values.put(key, e.getValue());
    }
    return apply(SlamConfig.defaults(), values, source);
  }

  /**
   * {@code base} with {@code values} applied, then {@link SlamConfig#validated() validated}.
   * Values are numbers ({@code null} for maxRange/maxUrange means "from the laser"); text is a
   * type error even when it looks like a number, so callers with text (command-line flags)
   * parse it first.
   *
   * @param sourceName where the values come from (file name, "command line"), for messages
   */
  public static SlamConfig apply(SlamConfig base, Map<String, Object> values, String sourceName) {
    SlamConfig config = base;
    for (Map.Entry<String, Object> e : values.entrySet()) {
      Parameter p = parameter(e.getKey(), sourceName);
      double value = number(p, e.getValue(), sourceName);
      try {
        config = config.with(p, value);
      } catch (IllegalArgumentException ex) {
        throw new ConfigException(sourceName + ": " + ex.getMessage(), ex);
      }
    }
    try {
      return config.validated();
    } catch (IllegalArgumentException ex) {
      throw new ConfigException(sourceName + ": " + ex.getMessage(), ex);
    }
  }

  private static Parameter parameter(String key, String source) {
    if (key == null) {
      throw new ConfigException(source + ": null: keys must be parameter names");
    }
    Parameter p = Parameter.byName(key);
    if (p != null) {
      return p;
    }
    if (NO_EFFECT.contains(key)) {
      throw new ConfigException(source + ": " + key
          + ": this slam_gmapping parameter has no effect in stormslam; remove it");
    }
    throw new ConfigException(source + ": " + key + ": unknown parameter; did you mean '"
        + closest(key).name() + "'?");
  }

  private static double number(Parameter p, Object value, String source) {
    if (value == null && Double.isNaN(p.defaultValue())) {
      return Double.NaN;
    }
    if (value instanceof Number n) {
      return n.doubleValue();
    }
    String got = value == null ? "null" : "'" + value + "' (" + kind(value) + ")";
    throw new ConfigException(source + ": " + p.name() + ": expected a number, got " + got);
  }

  private static String kind(Object value) {
    if (value instanceof String) {
      return "text";
    }
    if (value instanceof Boolean) {
      return "boolean";
    }
    if (value instanceof Map) {
      return "mapping";
    }
    if (value instanceof Iterable) {
      return "list";
    }
    return value.getClass().getSimpleName().toLowerCase(Locale.ROOT);
  }

  /** The parameter whose name is fewest edits away (ignoring case) from {@code key}. */
  static Parameter closest(String key) {
    Parameter best = null;
    int bestDistance = Integer.MAX_VALUE;
    for (Parameter p : Parameter.values()) {
      int d = editDistance(key.toLowerCase(Locale.ROOT), p.name().toLowerCase(Locale.ROOT));
      if (d < bestDistance) {
        best = p;
        bestDistance = d;
      }
    }
    return best;
  }

  /** Levenshtein distance, one row at a time. */
  static int editDistance(String a, String b) {
    int[] row = new int[b.length() + 1];
    for (int j = 0; j <= b.length(); j++) {
      row[j] = j;
    }
    for (int i = 1; i <= a.length(); i++) {
      int diagonal = row[0];
      row[0] = i;
      for (int j = 1; j <= b.length(); j++) {
        int above = row[j];
        int substitution = diagonal + (a.charAt(i - 1) == b.charAt(j - 1) ? 0 : 1);
        row[j] = Math.min(substitution, Math.min(above, row[j - 1]) + 1);
        diagonal = above;
      }
    }
    return row[b.length()];
  }
}
