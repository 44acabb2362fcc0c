package org.stormslam.cli;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.file.Files;
import java.nio.file.Path;
import java.security.SecureRandom;
import java.time.ZoneOffset;
import java.time.ZonedDateTime;
import java.time.format.DateTimeFormatter;
import java.util.ArrayList;
import java.util.Comparator;
import java.util.HexFormat;
import java.util.List;
import java.util.Map;
import java.util.concurrent.TimeUnit;
import java.util.stream.Stream;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.input.TrajectoryReader;
import org.stormslam.core.sensor.LaserReading;

/**
 * What {@code stormslam map} does around a running topology, wherever it runs (local mode or a
 * Storm cluster): names the session, has the gateway convert a bag once ({@link InputFile}),
 * replays the input through the gateway (which writes the map, the trajectory and the timings),
 * then adds the corrected CARMEN log and the configuration, as the serial path does.
 */
public final class GatewayReplay {

  private final RunFiles files;
  private final ReplayOptions options;
  private final PrintWriter err;
  private final String session;
  private final InputFile input;
  /** The session of the warm-up replay, once there was one. */
  private String warmUpSession;

  private GatewayReplay(RunFiles files, ReplayOptions options, PrintWriter err, String session,
      InputFile input) {
    this.files = files;
    this.options = options;
    this.err = err;
    this.session = session;
    this.input = input;
  }

  /** Checks the outputs and reads the input (a bag through the gateway's converter). */
  public static GatewayReplay prepare(RunFiles files, ReplayOptions options, PrintWriter err)
      throws IOException, InterruptedException {
    options.rate();
    options.window();
    OutputDir.prepare(files.out());
    String session = sessionId(files.input());
    return new GatewayReplay(files, options, err, session,
        InputFile.open(files.input(), files.out(), session, err));
  }

  public String session() {
    return session;
  }

  /** The sessions replayed: the warm-up's (if there was one) and this one's, for the clean-up. */
  public List<String> sessions() {
    return warmUpSession == null ? List.of(session) : List.of(warmUpSession, session);
  }

  public List<LaserReading> readings() {
    return input.readings();
  }

  /**
   * Replays the input to the topology that serves this session: the gateway registers in
   * ZooKeeper {@code zk} and talks to the broker at {@code brokerUrl}; it waits for a reply at
   * most what three step timeouts allow. Returns the gateway's exit code.
   */
  public int replay(String brokerUrl, String zk, int stepTimeoutSeconds)
      throws IOException, InterruptedException {
    return replay(session, files.out(), brokerUrl, zk, stepTimeoutSeconds);
  }

  /**
   * Replays the input as a session of its own before this one ({@link WarmUpOption}), into a
   * temporary directory removed afterwards. Returns the gateway's exit code.
   */
  public int warmUp(String brokerUrl, String zk, int stepTimeoutSeconds)
      throws IOException, InterruptedException {
    Path out = Files.createTempDirectory("stormslam-warm-up");
    try {
      err.println("stormslam: warming up: the input once as a session of its own");
      warmUpSession = sessionId(files.input());
      return replay(warmUpSession, out, brokerUrl, zk, stepTimeoutSeconds);
    } finally {
      try (Stream<Path> paths = Files.walk(out)) {
        for (Path f : paths.sorted(Comparator.reverseOrder()).toList()) {
          Files.delete(f);
        }
      }
    }
  }

  private int replay(String replayed, Path out, String brokerUrl, String zk,
      int stepTimeoutSeconds) throws IOException, InterruptedException {
    List<String> command = new ArrayList<>(List.of(InputFile.gatewayPython().toString(), "-m",
        "stormslam_gateway", "replay", input.file().toString(), "--zk", zk, "--session",
        replayed, "--rate", options.rate(), "--window", Integer.toString(options.window()),
        "--out", out.toString(), "--timeout",
        Integer.toString(Math.max(30, 4 * stepTimeoutSeconds))));
    if (!files.progress()) {
      command.add("--no-progress");
    }
    command.addAll(options.gatewayFlags());
    // the password travels in the environment, never on a command line
    ProcessBuilder pb = new ProcessBuilder(command).inheritIO();
    pb.environment().putAll(Map.of("STORMSLAM_BROKER_URL", brokerUrl));
    Process p = pb.start();
    if (!p.waitFor(6, TimeUnit.HOURS)) {
      p.destroyForcibly();
      err.println("stormslam: the gateway replay did not finish");
      return 1;
    }
    return p.exitValue();
  }

  /** trajectory.clf (where the laser allows), config.yaml and the asked-for pictures. */
  public void finish(SlamConfig config) throws IOException {
    Path out = files.out();
    RunOutputs.writeCorrectedLog(input.readings(),
        TrajectoryReader.readTum(out.resolve("trajectory.tum")), out)
        .ifPresent(why -> err.println("trajectory.clf not written: " + why));
    RunOutputs.writeConfig(config, out);
    files.drawTrajectoryIfAsked();
  }

  /**
   * {@code <input stem, 28 characters at most>-<UTC time>-<16 random hex digits>}, as the
   * gateway names sessions: the queue names derive from it and are not to be guessed.
   */
  static String sessionId(Path input) {
    String stem = input.getFileName().toString().replaceFirst("\\.[^.]*$", "")
        .replaceAll("[^A-Za-z0-9_-]", "_");
    stem = stem.isEmpty() ? "input" : stem.substring(0, Math.min(stem.length(), 28));
    String time = ZonedDateTime.now(ZoneOffset.UTC)
        .format(DateTimeFormatter.ofPattern("yyyyMMdd'T'HHmmss"));
    return stem + "-" + time + "-" + HexFormat.of().toHexDigits(RANDOM.nextLong());
  }

  private static final SecureRandom RANDOM = new SecureRandom();
}
