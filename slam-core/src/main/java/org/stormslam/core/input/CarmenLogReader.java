package org.stormslam.core.input;

import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Collections;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.TreeMap;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

/**
 * Reads a CARMEN log ({@code .clf}, {@code .log}) into laser readings, in file order.
 * {@code docs/input-formats.md} states the same rules for the Python gateway, which must match
 * them exactly.
 *
 * <p>Lines are blank-separated fields; the first is the message name.
 *
 * <ul>
 *   <li>{@code FLASER n r1..rn x y θ odom_x odom_y odom_θ ipc_ts host logger_ts} (exactly n+11
 *       fields): stamp = ipc_ts, odometry = (odom_x, odom_y, odom_θ), ranges parsed straight to
 *       float32. The beam angles are implied by n: increment π/(n−1) for odd n, π/n for even n
 *       (180 and 181 beams: 1°, 360 and 361: 0.5°), symmetric about 0, i.e. angleMin =
 *       −(n−1)/2·increment; a single beam (n = 1) points straight ahead. rangeMin = 0. Mounting
 *       = (d, 0, 0) for {@code PARAM robot_frontlaser_offset d}, else zero (the FLASER pose is
 *       then the laser's pose). rangeMax = the value of {@code PARAM robot_front_laser_max} or
 *       {@code PARAM laser_front_laser_max_range} when the log has one (anywhere in the file; the
 *       last one wins), else the largest finite FLASER range in the file — the logs of the
 *       Freiburg benchmark carry no limit: ACES reports 50.0 for "no return", Intel reaches
 *       81.83, and those largest values then count as "no return".
 *   <li>{@code ROBOTLASER1 type start_angle fov res maxrange accuracy remission_mode n r1..rn
 *       nrem rem1..remnrem laser_x laser_y laser_θ robot_x robot_y robot_θ tv rv fwd side turn
 *       ipc_ts host logger_ts} (exactly n+nrem+24 fields): angleMin = start_angle, increment =
 *       res, rangeMin = 0, rangeMax = maxrange, odometry = robot pose, mounting = laser pose ⊖
 *       robot pose, stamp = ipc_ts.
 *   <li>{@code ODOM x y θ tv rv accel ipc_ts host logger_ts}: not a reading, but checked.
 *   <li>Other {@code PARAM}, {@code SYNC}, {@code TRUEPOS}, {@code RLASER}, {@code NMEA*}, lines
 *       starting with {@code #}, blank lines: skipped. Any other message name: skipped and
 *       counted in {@link CarmenLog#skippedMessages()}.
 * </ul>
 *
 * <p>Range values are kept as written (NaN, inf, zero, negative included): classifying beams is
 * the filter's job. A field that is not a number, a wrong field count, or n outside [1,
 * {@link LaserParams#MAX_BEAMS}] is a {@link LogFormatException} naming {@code file:line}.
 */
public final class CarmenLogReader {

  /** Message names that are not readings and are skipped without being counted. */
  private static final Set<String> IGNORED = Set.of("SYNC", "TRUEPOS", "RLASER");

  /** PARAM names that give the front laser's range limit. */
  private static final Set<String> RANGE_MAX_PARAMS =
      Set.of("robot_front_laser_max", "laser_front_laser_max_range");

  private static final String OFFSET_PARAM = "robot_frontlaser_offset";

  /**
   * The readings of a log, and how many lines of each unknown message name were skipped.
   *
   * @param skippedMessages unknown message name → number of lines, sorted by name
   */
  public record CarmenLog(List<LaserReading> readings, Map<String, Integer> skippedMessages) {}

  private CarmenLogReader() {}

  public static List<LaserReading> read(Path file) throws IOException {
    return parse(file).readings();
  }

  public static CarmenLog parse(Path file) throws IOException {
    try (LineInput in = LineInput.open(file)) {
      return new Parser(in).parse();
    }
  }

  /** True when {@code name} is a CARMEN message name this reader understands or skips. */
  static boolean isMessageName(String name) {
    return name.equals("FLASER") || name.equals("ROBOTLASER1") || name.equals("ODOM")
        || name.equals("PARAM") || IGNORED.contains(name) || name.startsWith("NMEA");
  }

  /**
   * The beam geometry CARMEN implies for an n-beam FLASER scan (see the class comment). The
   * writer uses it too, to check that a reading can be written as FLASER.
   */
  public static LaserParams flaserGeometry(int n, double rangeMax, Pose2D mounting) {
    double increment = n == 1 ? Math.PI : (n % 2 == 1 ? Math.PI / (n - 1) : Math.PI / n);
    return new LaserParams(n, -(n - 1) / 2.0 * increment, increment, 0, rangeMax, mounting);
  }

  /** A reading whose laser geometry may only be known at the end of the file. */
  private record Pending(int line, double stamp, Pose2D odometry, LaserParams laser,
      float[] ranges) {}

  /** The state of one pass over a log. */
  private static final class Parser {
    private final LineInput in;
    private final List<Pending> pending = new ArrayList<>();
    private final Map<String, Integer> skipped = new TreeMap<>();
    private double paramRangeMax = Double.NaN;
    private double frontLaserOffset;
    private double largestFlaserRange = Double.NEGATIVE_INFINITY;

    Parser(LineInput in) {
      this.in = in;
    }

    CarmenLog parse() throws IOException {
      for (String line = in.nextLine(); line != null; line = in.nextLine()) {
        String[] f = LineInput.splitOnBlanks(line);
        if (f.length == 0 || f[0].startsWith("#")) {
          continue;
        }
        switch (f[0]) {
          case "FLASER" -> flaser(f);
          case "ROBOTLASER1" -> robotLaser(f);
          case "ODOM" -> odom(f);
          case "PARAM" -> param(f);
          default -> {
            if (!isMessageName(f[0])) {
              skipped.merge(f[0], 1, Integer::sum);
            }
          }
        }
      }
      return new CarmenLog(finish(), Collections.unmodifiableMap(skipped));
    }

    private void flaser(String[] f) throws LogFormatException {
      int n = beamCount(f, 1, "FLASER");
      in.expectFieldCount(f, n + 11, "FLASER with " + n + " beams");
      float[] ranges = ranges(f, 2, n);
      for (float r : ranges) {
        if (Float.isFinite(r) && r > largestFlaserRange) {
          largestFlaserRange = r;
        }
      }
      pose(f, n + 2, "x y θ");
      Pose2D odometry = pose(f, n + 5, "odom_x odom_y odom_θ");
      double stamp = in.parseDouble(f[n + 8], "ipc_timestamp");
      in.parseDouble(f[n + 10], "logger_timestamp");
      pending.add(new Pending(in.lineNumber(), stamp, odometry, null, ranges));
    }

    private void robotLaser(String[] f) throws LogFormatException {
      int n = beamCount(f, 8, "ROBOTLASER1");
      if (f.length < n + 10) {
        throw in.error("ROBOTLASER1 with " + n + " beams: line ends before the remission count");
      }
      int nrem = in.parseInt(f[n + 9], "remission count");
      if (nrem < 0 || nrem > LaserParams.MAX_BEAMS) {
        throw in.error("remission count " + nrem + " outside [0, " + LaserParams.MAX_BEAMS + "]");
      }
      in.expectFieldCount(f, n + nrem + 24,
          "ROBOTLASER1 with " + n + " beams and " + nrem + " remissions");
      in.parseDouble(f[1], "laser type");
      double startAngle = in.parseDouble(f[2], "start_angle");
      in.parseDouble(f[3], "fov");
      double resolution = in.parseDouble(f[4], "angular resolution");
      double maxRange = in.parseDouble(f[5], "maxrange");
      in.parseDouble(f[6], "accuracy");
      in.parseDouble(f[7], "remission_mode");
      float[] ranges = ranges(f, 9, n);
      for (int i = n + 10; i < n + 10 + nrem; i++) {
        in.parseDouble(f[i], "remission");
      }
      int k = n + nrem + 10;
      Pose2D laserPose = pose(f, k, "laser_x laser_y laser_θ");
      Pose2D robotPose = pose(f, k + 3, "robot_x robot_y robot_θ");
      for (int i = k + 6; i < k + 11; i++) {
        in.parseDouble(f[i], "velocity field");
      }
      double stamp = in.parseDouble(f[k + 11], "ipc_timestamp");
      in.parseDouble(f[k + 13], "logger_timestamp");
      LaserParams laser;
      try {
        laser = new LaserParams(
            n, startAngle, resolution, 0, maxRange, laserPose.ominus(robotPose));
      } catch (IllegalArgumentException e) {
        throw in.error(e.getMessage());
      }
      pending.add(new Pending(in.lineNumber(), stamp, robotPose, laser, ranges));
    }

    private void odom(String[] f) throws LogFormatException {
      in.expectFieldCount(f, 10, "ODOM");
      for (int i = 1; i <= 7; i++) {
        in.parseDouble(f[i], "ODOM field " + i);
      }
      in.parseDouble(f[9], "logger_timestamp");
    }

    private void param(String[] f) throws LogFormatException {
      if (f.length < 3) {
        throw in.error("PARAM needs a name and a value");
      }
      if (RANGE_MAX_PARAMS.contains(f[1])) {
        paramRangeMax = in.parseDouble(f[2], f[1]);
        if (!(paramRangeMax > 0) || Double.isInfinite(paramRangeMax)) {
          throw in.error(f[1] + ": range limit must be positive and finite: " + f[2]);
        }
      } else if (f[1].equals(OFFSET_PARAM)) {
        frontLaserOffset = in.parseDouble(f[2], f[1]);
        if (!Double.isFinite(frontLaserOffset)) {
          throw in.error(f[1] + ": offset must be finite: " + f[2]);
        }
      }
    }

    private int beamCount(String[] f, int index, String message) throws LogFormatException {
      if (f.length <= index) {
        throw in.error(message + ": line ends before the beam count");
      }
      int n = in.parseInt(f[index], "beam count");
      if (n < 1 || n > LaserParams.MAX_BEAMS) {
        throw in.error("beam count " + n + " outside [1, " + LaserParams.MAX_BEAMS + "]");
      }
      return n;
    }

    private float[] ranges(String[] f, int first, int n) throws LogFormatException {
      float[] ranges = new float[n];
      for (int i = 0; i < n; i++) {
        ranges[i] = in.parseFloat(f[first + i], "range " + i);
      }
      return ranges;
    }

    private Pose2D pose(String[] f, int first, String what) throws LogFormatException {
      return new Pose2D(in.parseDouble(f[first], what), in.parseDouble(f[first + 1], what),
          in.parseDouble(f[first + 2], what));
    }

    /** Gives the FLASER readings their laser, now that the whole file has been seen. */
    private List<LaserReading> finish() throws LogFormatException {
      double rangeMax = Double.isNaN(paramRangeMax) ? largestFlaserRange : paramRangeMax;
      Pose2D mounting = new Pose2D(frontLaserOffset, 0, 0);
      Map<Integer, LaserParams> flaserLasers = new TreeMap<>();
      List<LaserReading> readings = new ArrayList<>(pending.size());
      for (Pending p : pending) {
        try {
          LaserParams laser = p.laser();
          if (laser == null) {
            if (!(rangeMax > 0)) {
              throw new IllegalArgumentException("cannot tell the laser's range limit: no PARAM "
                  + "robot_front_laser_max and no positive finite range in the file");
            }
            laser = flaserLasers.computeIfAbsent(
                p.ranges().length, n -> flaserGeometry(n, rangeMax, mounting));
          }
          readings.add(new LaserReading(p.stamp(), p.odometry(), laser, p.ranges()));
        } catch (IllegalArgumentException e) {
          throw new LogFormatException(in.file(), p.line(), e.getMessage());
        }
      }
      return Collections.unmodifiableList(readings);
    }
  }
}
