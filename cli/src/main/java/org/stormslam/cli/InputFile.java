package org.stormslam.cli;

import java.io.IOException;
import java.io.PrintWriter;
import java.nio.charset.StandardCharsets;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.List;
import java.util.concurrent.TimeUnit;
import org.stormslam.core.input.LogReaders;
import org.stormslam.core.input.LogReaders.Format;
import org.stormslam.core.sensor.LaserReading;

/**
 * The INPUT of a {@code map} command, recognised by content ({@link LogReaders#detect}), and its
 * readings. slam-core reads CARMEN logs, Simbad CSV and wire files itself; a bag is converted
 * once by the gateway ({@code stormslam_gateway convert}) into {@code OUT/input.bin}, so that
 * serial and distributed runs — and the gateway's replay — use one bag reader, one
 * odometry pairing and one tf implementation, and see the same readings.
 *
 * @param file what the readings were read from: the input itself, or the converted bag
 * @param readings at least one
 */
public record InputFile(Path file, List<LaserReading> readings) {

  private static final String GATEWAY_ERROR = "stormslam: error: ";

  /**
   * Opens {@code input}; a bag is converted into {@code out}, with {@code session} (or the
   * gateway's own id, when null) in its frames. Every input that cannot be used is a
   * {@link UsageException} or {@link org.stormslam.core.input.LogFormatException} naming the
   * file and the reason.
   */
  public static InputFile open(Path input, Path out, String session, PrintWriter err)
      throws IOException, InterruptedException {
    Path file = input;
    if (LogReaders.detect(input) == Format.BAG) {
      file = out.resolve("input.bin");
      List<String> convert = new ArrayList<>(List.of(gatewayPython().toString(), "-m",
          "stormslam_gateway", "convert", input.toString(), file.toString()));
      if (session != null) {
        convert.addAll(List.of("--session", session));
      }
      convert(convert, input, err);
    }
    List<LaserReading> readings = LogReaders.read(file);
    if (readings.isEmpty()) {
      throw new UsageException(input + ": no laser readings in the file");
    }
    return new InputFile(file, readings);
  }

  /** The Python of the gateway's virtual environment ({@code tools/setup-python.sh} makes it). */
  public static Path gatewayPython() {
    Path root = Path.of(System.getProperty("stormslam.root", ".")).toAbsolutePath();
    return root.resolve(".venv/bin/python");
  }

  /**
   * Runs the converter; its messages are passed on, and its one-line error, when it fails,
   * becomes this command's.
   */
  private static void convert(List<String> command, Path input, PrintWriter err)
      throws IOException, InterruptedException {
    if (!Files.isExecutable(Path.of(command.get(0)))) {
      throw new UsageException(input + ": a bag, and the gateway that converts bags is not"
          + " installed (" + command.get(0) + "; ./stormslam sets it up)");
    }
    Process p = new ProcessBuilder(command).redirectOutput(ProcessBuilder.Redirect.INHERIT)
        .start();
    String messages = new String(p.getErrorStream().readAllBytes(), StandardCharsets.UTF_8);
    if (!p.waitFor(1, TimeUnit.MINUTES)) {
      p.destroyForcibly();
      throw new IOException(input + ": the bag converter did not exit");
    }
    List<String> lines = messages.lines().filter(l -> !l.isBlank()).toList();
    if (p.exitValue() == 0) {
      lines.forEach(err::println);
      return;
    }
    String last = lines.isEmpty() ? "" : lines.get(lines.size() - 1);
    if (last.startsWith(GATEWAY_ERROR)) {
      throw new UsageException(last.substring(GATEWAY_ERROR.length()));
    }
    throw new IOException(input + ": the bag converter failed (exit " + p.exitValue() + ")"
        + (last.isEmpty() ? "" : ": " + last));
  }
}
