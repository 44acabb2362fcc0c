package org.stormslam.cli;

import java.nio.file.Path;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import org.stormslam.core.config.Parameter;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.config.SlamConfigLoader;
import picocli.CommandLine.Option;

/**
 * The filter's configuration on a command line: a YAML file of GMapping parameters, then
 * {@code --particles}, {@code --seed} and {@code --set KEY=VALUE}, which win over the file.
 * Shared by the serial and the distributed {@code map} commands.
 */
public final class ConfigOptions {

  @Option(names = "--config", paramLabel = "FILE", description = "YAML of GMapping parameters")
  Path config;

  @Option(names = "--particles", paramLabel = "N", description = "overrides the config")
  Integer particles;

  @Option(names = "--seed", paramLabel = "S", description = "overrides the config")
  Long seed;

  @Option(
      names = "--set",
      paramLabel = "KEY=VALUE",
      description = "any parameter, e.g. --set maxUrange=30 (repeatable; wins over the file)")
  List<String> overrides = List.of();

  /** The configuration these options describe (validated). */
  public SlamConfig effective() {
    SlamConfig cfg = config == null ? SlamConfig.defaults() : SlamConfigLoader.load(config);
    Map<String, Object> flags = new LinkedHashMap<>();
    for (String kv : overrides) {
      int eq = kv.indexOf('=');
      if (eq <= 0) {
        throw new IllegalArgumentException("--set " + kv + ": expected KEY=VALUE");
      }
      String value = kv.substring(eq + 1).trim();
      try {
        flags.put(kv.substring(0, eq).trim(), Double.valueOf(value));
      } catch (NumberFormatException e) {
        throw new IllegalArgumentException("--set " + kv + ": '" + value + "' is not a number");
      }
    }
    if (particles != null) {
      flags.put(Parameter.particles.name(), particles);
    }
    if (seed != null) {
      flags.put(Parameter.seed.name(), seed);
    }
    return SlamConfigLoader.apply(cfg, flags, "command line");
  }
}
