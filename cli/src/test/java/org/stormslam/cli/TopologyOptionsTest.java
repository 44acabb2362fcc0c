package org.stormslam.cli;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.List;
import java.util.Map;
import org.junit.jupiter.api.Test;
import org.stormslam.cli.cluster.SubmitTopology;
import org.stormslam.cli.local.LocalMapCommand;
import org.stormslam.topology.checkpoint.Checkpoints;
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
        "--particles", "--seed", "--set", "--checkpoint-interval", "--checkpoint-store",
        "--checkpoint-redis")) {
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

  private static Map<String, Object> checkpoints(boolean cluster, String... args) {
    TopologyOptions options = new TopologyOptions();
    new CommandLine(options).parseArgs(args);
    return options.checkpointConf(cluster);
  }

  @Test
  void localModeCheckpointsInMemoryAndAClusterInRedis() {
    assertEquals(Map.of(Checkpoints.KEY_STORE, "memory", Checkpoints.KEY_INTERVAL, 25),
        checkpoints(false));
    assertEquals(Map.of(Checkpoints.KEY_STORE, "redis", Checkpoints.KEY_INTERVAL, 25,
        Checkpoints.KEY_REDIS_URL, Checkpoints.REDIS_FROM_WORKER_ENVIRONMENT), checkpoints(true));
    assertEquals(Map.of(Checkpoints.KEY_STORE, "redis", Checkpoints.KEY_INTERVAL, 10,
        Checkpoints.KEY_REDIS_URL, "redis://10.0.0.5:6380/2"), checkpoints(false,
            "--checkpoint-store", "redis", "--checkpoint-redis", "redis://10.0.0.5:6380/2",
            "--checkpoint-interval", "10"));
  }

  @Test
  void noCheckpointsWithIntervalZeroOrStoreNone() {
    assertEquals(Map.of(Checkpoints.KEY_STORE, "none"),
        checkpoints(true, "--checkpoint-interval", "0"));
    assertEquals(Map.of(Checkpoints.KEY_STORE, "none"),
        checkpoints(false, "--checkpoint-store", "none"));
  }

  @Test
  void aBadStoreIntervalOrUrlIsAOneLineError() {
    assertThrows(UsageException.class, () -> checkpoints(false, "--checkpoint-store", "disk"));
    assertThrows(UsageException.class, () -> checkpoints(false, "--checkpoint-interval", "-1"));
    UsageException e = assertThrows(UsageException.class, () -> checkpoints(false,
        "--checkpoint-store", "redis", "--checkpoint-redis", "http://:s3cret@h/"));
    assertFalse(e.getMessage().contains("s3cret"), e.getMessage());
  }

  @Test
  void aClusterTakesNoRedisPasswordOnTheCommandLine() {
    UsageException e = assertThrows(UsageException.class, () -> checkpoints(true,
        "--checkpoint-redis", "redis://:s3cret@10.0.0.5:6379/0"));
    assertTrue(e.getMessage().contains("STORMSLAM_REDIS_URL"), e.getMessage());
    assertFalse(e.getMessage().contains("s3cret"), e.getMessage());
  }
}
