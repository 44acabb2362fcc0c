package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;

import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.cli.cluster.SubmitTopology;
import org.stormslam.cli.local.LocalMapCommand;
import org.stormslam.topology.settings.TopologySettings;
import picocli.CommandLine;
import picocli.CommandLine.Model.OptionSpec;

/** Each option means the same, with the same type and default, for every command that has it. */
class TopologyOptionsTest {

  private static OptionSpec option(Object command, String name) {
    return new CommandLine(command).getCommandSpec().findOption(name);
  }

  @Test
  void localMapAndSubmitShareEachOptionsTypeAndDefault() {
    for (String name : List.of("--parallelism", "--step-timeout", "--zk", "--config",
        "--particles", "--seed", "--set")) {
      OptionSpec local = option(new LocalMapCommand(), name);
      OptionSpec submit = option(new SubmitTopology(), name);
      assertEquals(local.type(), submit.type(), name);
      assertEquals(local.defaultValue(), submit.defaultValue(), name);
    }
    assertEquals("2", option(new SubmitTopology(), "--parallelism").defaultValue());
  }

  @Test
  void serialAndLocalMapShareTheirFilesAndParameters() {
    for (String name : List.of("--out", "--no-progress", "--config", "--particles", "--seed",
        "--set")) {
      OptionSpec serial = option(new MapCommand(), name);
      OptionSpec local = option(new LocalMapCommand(), name);
      assertEquals(serial.type(), local.type(), name);
      assertEquals(serial.defaultValue(), local.defaultValue(), name);
    }
  }

  @Test
  void theStepTimeoutDefaultIsTheTopologys() {
    assertEquals(TopologySettings.DEFAULT_STEP_TIMEOUT.toSeconds(),
        Long.parseLong(option(new LocalMapCommand(), "--step-timeout").defaultValue()));
  }
}
