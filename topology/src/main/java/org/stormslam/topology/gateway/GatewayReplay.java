package org.stormslam.topology.gateway;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.file.Files;
import java.nio.file.Path;
import java.time.ZoneOffset;
import java.time.ZonedDateTime;
import java.time.format.DateTimeFormatter;
import java.util.ArrayList;
import java.util.List;
import java.util.Locale;
import java.util.Map;
import java.util.concurrent.TimeUnit;
import org.stormslam.core.cli.RunOutputs;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.io.LogReaders;
import org.stormslam.core.io.TrajectoryReader;
import org.stormslam.core.sensor.LaserReading;

/**
 * What {@code stormslam map} does around a running topology, wherever it runs (local mode or
 * a Storm cluster): names the session, has the Python gateway convert a bag once, replays the
 * input through the gateway (which writes the map, the trajectory and the timings), then adds
 * the corrected CARMEN log and the configuration, as the serial path does.
 */
public final class GatewayReplay {

  private final Path python;
  private final Path input;
  private final Path out;
  private final PrintWriter err;
  private final String session;
  private Path replayed;

  /** {@code root}: the repository, whose {@code .venv} holds the gateway. */
  public GatewayReplay(Path root, Path input, MapRunOptions run, PrintWriter err)
      throws IOException {
    this.python = root.resolve(".venv/bin/python");
    this.input = input;
    this.out = run.out;
    this.err = err;
    this.session = sessionId(input);
    Files.createDirectories(out);
  }

  public String session() {
    return session;
  }

  /**
   * The readings the replay sends: a bag is converted to a wire-format file first, so that the
   * replay and trajectory.clf see the same readings.
   */
  public List<LaserReading> prepare() throws IOException, InterruptedException {
    replayed = input;
    if (!readableHere(input)) {
      replayed = out.resolve("input.bin");
      int code = run(List.of(python.toString(), "-m", "stormslam_gateway", "convert",
          input.toString(), replayed.toString(), "--session", session), Map.of());
      if (code != 0) {
        throw new IOException("the gateway could not convert " + input + " (exit " + code + ")");
      }
    }
    return LogReaders.read(replayed);
  }

  /**
   * Replays the prepared input to the topology that serves this session: the gateway registers
   * in ZooKeeper {@code zk} and talks to the broker at {@code brokerUrl}. Returns its exit code.
   */
  public int replay(String brokerUrl, String zk, MapRunOptions run)
      throws IOException, InterruptedException {
    List<String> replay = new ArrayList<>(List.of(python.toString(), "-m", "stormslam_gateway",
        "replay", replayed.toString(), "--zk", zk, "--session", session, "--rate", run.rate,
        "--window", Integer.toString(run.window), "--out", out.toString(),
        "--timeout", Integer.toString(run.replyTimeoutSeconds())));
    if (run.noProgress) {
      replay.add("--no-progress");
    }
    // the password travels in the environment, never on a command line
    return run(replay, Map.of("STORMSLAM_BROKER_URL", brokerUrl));
  }

  /** trajectory.clf (where the laser allows) and config.yaml beside the gateway's outputs. */
  public void finish(List<LaserReading> readings, SlamConfig config) throws IOException {
    RunOutputs.writeCorrectedLog(readings, TrajectoryReader.readTum(out.resolve("trajectory.tum")),
        out).ifPresent(why -> err.println("trajectory.clf not written: " + why));
    RunOutputs.writeConfig(config, out);
  }

  private static boolean readableHere(Path input) {
    String name = input.getFileName().toString().toLowerCase(Locale.ROOT);
    return !Files.isDirectory(input) && !name.endsWith(".bag") && !name.endsWith(".mcap")
        && !name.endsWith(".db3");
  }

  /** {@code <input stem>-<UTC time>-<pid>}, as the gateway names sessions. */
  static String sessionId(Path input) {
    String stem = input.getFileName().toString().replaceFirst("\\.[^.]*$", "")
        .replaceAll("[^A-Za-z0-9_-]", "_");
    String time = ZonedDateTime.now(ZoneOffset.UTC)
        .format(DateTimeFormatter.ofPattern("yyyyMMdd'T'HHmmss"));
    String id = stem + "-" + time + "-" + ProcessHandle.current().pid();
    return id.length() <= 64 ? id : id.substring(id.length() - 64);
  }

  private int run(List<String> command, Map<String, String> env)
      throws IOException, InterruptedException {
    ProcessBuilder pb = new ProcessBuilder(command).inheritIO();
    pb.environment().putAll(env);
    Process p = pb.start();
    if (!p.waitFor(6, TimeUnit.HOURS)) {
      p.destroyForcibly();
      err.println("stormslam: " + command.get(3) + " did not finish");
      return 1;
    }
    return p.exitValue();
  }
}
