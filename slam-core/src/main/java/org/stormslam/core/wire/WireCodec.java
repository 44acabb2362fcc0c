package org.stormslam.core.wire;

import java.nio.ByteBuffer;
import java.nio.ByteOrder;
import java.nio.CharBuffer;
import java.nio.charset.CharacterCodingException;
import java.nio.charset.StandardCharsets;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.WireFormatException.Kind;

/**
 * Encodes and decodes frames of the wire format (docs/wire-format.md). Stateless and thread-safe.
 * Decoding applies the checks in the order the specification lists them.
 */
public final class WireCodec {

  private WireCodec() {}

  // ------------------------------------------------------------------ encoding

  public static byte[] encode(WireMessage message) {
    if (message instanceof ScanFrame s) {
      return encodeScan(s);
    }
    if (message instanceof PoseReply p) {
      return encodePose(p);
    }
    if (message instanceof MapReply m) {
      return encodeMap(m);
    }
    return encodeTrajectory((TrajectoryReply) message);
  }

  private static byte[] encodeScan(ScanFrame s) {
    LaserReading r = s.reading();
    LaserParams l = r.laser();
    byte[] session = utf8(s.session());
    ByteBuffer b = frame(WireFormat.TYPE_SCAN, 1 + session.length + 8 + 8 * 11 + 4 + 4 * l.beamCount());
    putName(b, session);
    b.putLong(s.sequence()).putDouble(r.stamp());
    putPose(b, r.odometry());
    putPose(b, l.mounting());
    b.putDouble(l.angleMin()).putDouble(l.angleIncrement());
    b.putDouble(l.rangeMin()).putDouble(l.rangeMax());
    b.putInt(l.beamCount());
    for (float range : r.ranges()) {
      b.putFloat(range);
    }
    return b.array();
  }

  private static byte[] encodePose(PoseReply p) {
    byte[] session = utf8(p.session());
    List<byte[]> names = new ArrayList<>();
    int timingBytes = 0;
    for (PoseReply.Timing t : p.timings()) {
      byte[] name = utf8(t.name());
      names.add(name);
      timingBytes += 1 + name.length + 8;
    }
    ByteBuffer b =
        frame(WireFormat.TYPE_POSE_REPLY, 1 + session.length + 16 + 8 * 12 + 2 + timingBytes);
    putName(b, session);
    b.putLong(p.step()).putLong(p.sequence());
    putPose(b, p.pose());
    for (double c : p.covariance()) {
      b.putDouble(c);
    }
    b.putShort((short) p.timings().size());
    for (int i = 0; i < names.size(); i++) {
      putName(b, names.get(i));
      b.putDouble(p.timings().get(i).millis());
    }
    return b.array();
  }

  private static byte[] encodeMap(MapReply m) {
    OccupancyMap map = m.map();
    byte[] session = utf8(m.session());
    ByteBuffer b = frame(WireFormat.TYPE_MAP_REPLY, 1 + session.length + 8 + 8 + 24 + map.cells().length);
    putName(b, session);
    b.putLong(m.step()).putInt(map.width()).putInt(map.height());
    b.putDouble(map.resolution()).putDouble(map.originX()).putDouble(map.originY());
    b.put(map.cells());
    return b.array();
  }

  private static byte[] encodeTrajectory(TrajectoryReply t) {
    byte[] session = utf8(t.session());
    int n = t.size();
    ByteBuffer b =
        frame(WireFormat.TYPE_TRAJECTORY_REPLY,
            1 + session.length + 8 + 4 + WireFormat.TRAJECTORY_POSE_BYTES * n);
    putName(b, session);
    b.putLong(t.step()).putInt(n);
    for (int i = 0; i < n; i++) {
      b.putLong(t.sequence(i));
      putPose(b, t.pose(i));
    }
    return b.array();
  }

  private static ByteBuffer frame(int type, int bodyLength) {
    ByteBuffer b =
        ByteBuffer.allocate(WireFormat.HEADER_SIZE + bodyLength).order(ByteOrder.LITTLE_ENDIAN);
    b.put(WireFormat.MAGIC).putShort((short) WireFormat.VERSION).putShort((short) type);
    return b.putInt(bodyLength);
  }

  private static byte[] utf8(String s) {
    return s.getBytes(StandardCharsets.UTF_8);
  }

  private static void putName(ByteBuffer b, byte[] name) {
    b.put((byte) name.length).put(name);
  }

  private static void putPose(ByteBuffer b, Pose2D p) {
    b.putDouble(p.x()).putDouble(p.y()).putDouble(p.theta());
  }

  // ------------------------------------------------------------------ decoding

  /** Decodes exactly one frame: {@code bytes} must hold the frame and nothing after it. */
  public static WireMessage decode(byte[] bytes) throws WireFormatException {
    return decode(ByteBuffer.wrap(bytes));
  }

  /** Decodes a scan frame; any other message type is refused as {@code unknown_type}. */
  public static ScanFrame decodeScan(byte[] bytes) throws WireFormatException {
    WireMessage m = decode(bytes);
    if (m instanceof ScanFrame s) {
      return s;
    }
    throw new WireFormatException(Kind.UNKNOWN_TYPE, "expected a scan, got " + m.getClass().getSimpleName());
  }

  /** Decodes the frame filling {@code frame} from its position to its limit. */
  static WireMessage decode(ByteBuffer frame) throws WireFormatException {
    ByteBuffer b = frame.slice().order(ByteOrder.LITTLE_ENDIAN);
    long bodyLength = checkHeader(b);
    long end = WireFormat.HEADER_SIZE + bodyLength;
    if (b.remaining() < end) {
      throw new WireFormatException(Kind.TRUNCATED, b.remaining() + " bytes, the frame declares " + end);
    }
    if (b.remaining() > end) {
      throw new WireFormatException(Kind.TRAILING_BYTES, (b.remaining() - end) + " bytes after the frame");
    }
    int type = b.getShort(6) & 0xFFFF;
    ByteBuffer body = b.position(WireFormat.HEADER_SIZE).slice().order(ByteOrder.LITTLE_ENDIAN);
    Body in = new Body(body);
    String session = in.name("session", WireFormat.MAX_SESSION_BYTES);
    try {
      return switch (type) {
        case WireFormat.TYPE_SCAN -> decodeScanBody(in, session);
        case WireFormat.TYPE_POSE_REPLY -> decodePoseBody(in, session);
        case WireFormat.TYPE_MAP_REPLY -> decodeMapBody(in, session);
        default -> decodeTrajectoryBody(in, session);
      };
    } catch (IllegalArgumentException e) {
      throw new WireFormatException(Kind.INVALID_VALUE, e.getMessage());
    }
  }

  /**
   * Checks the header at the buffer's position (without consuming it) and returns the body
   * length; enough for a reader to find where the frame ends.
   */
  static long checkHeader(ByteBuffer buffer) throws WireFormatException {
    ByteBuffer b = buffer.duplicate().order(ByteOrder.LITTLE_ENDIAN);
    int p = b.position();
    if (b.remaining() < WireFormat.HEADER_SIZE) {
      throw new WireFormatException(
          Kind.TRUNCATED, b.remaining() + " bytes, a header needs " + WireFormat.HEADER_SIZE);
    }
    byte[] magic = new byte[4];
    b.get(p, magic);
    if (!Arrays.equals(magic, WireFormat.MAGIC)) {
      throw new WireFormatException(Kind.BAD_MAGIC, "magic " + Arrays.toString(magic));
    }
    int version = b.getShort(p + 4) & 0xFFFF;
    if (version != WireFormat.VERSION) {
      throw new WireFormatException(
          Kind.UNKNOWN_VERSION, "version " + version + ", this reader knows " + WireFormat.VERSION);
    }
    int type = b.getShort(p + 6) & 0xFFFF;
    if (type < WireFormat.TYPE_SCAN || type > WireFormat.TYPE_TRAJECTORY_REPLY) {
      throw new WireFormatException(Kind.UNKNOWN_TYPE, "message type " + type);
    }
    long length = b.getInt(p + 8) & 0xFFFFFFFFL;
    if (WireFormat.HEADER_SIZE + length > WireFormat.MAX_FRAME_BYTES) {
      throw new WireFormatException(
          Kind.OVERSIZED,
          "frame of " + (WireFormat.HEADER_SIZE + length) + " bytes, limit " + WireFormat.MAX_FRAME_BYTES);
    }
    return length;
  }

  private static ScanFrame decodeScanBody(Body in, String session) throws WireFormatException {
    long sequence = in.buf(8 + 8 * 11 + 4, "scan fields").getLong();
    double stamp = in.b.getDouble();
    Pose2D odometry = in.pose();
    Pose2D mounting = in.pose();
    double angleMin = in.b.getDouble();
    double angleIncrement = in.b.getDouble();
    double rangeMin = in.b.getDouble();
    double rangeMax = in.b.getDouble();
    long n = in.b.getInt() & 0xFFFFFFFFL;
    if (n > WireFormat.MAX_BEAMS) {
      throw new WireFormatException(Kind.OVERSIZED, n + " beams, limit " + WireFormat.MAX_BEAMS);
    }
    if (in.b.remaining() != 4 * n) {
      throw new WireFormatException(
          Kind.INCONSISTENT_BEAM_COUNT,
          "beam count " + n + " needs " + 4 * n + " bytes of ranges, body has " + in.b.remaining());
    }
    float[] ranges = new float[(int) n];
    in.b.asFloatBuffer().get(ranges);
    LaserParams laser =
        new LaserParams((int) n, angleMin, angleIncrement, rangeMin, rangeMax, mounting);
    return new ScanFrame(session, sequence, new LaserReading(stamp, odometry, laser, ranges));
  }

  private static PoseReply decodePoseBody(Body in, String session) throws WireFormatException {
    long step = in.buf(16 + 8 * 12 + 2, "pose fields").getLong();
    long sequence = in.b.getLong();
    Pose2D pose = in.pose();
    double[] covariance = new double[9];
    for (int i = 0; i < 9; i++) {
      covariance[i] = in.b.getDouble();
    }
    int count = in.b.getShort() & 0xFFFF;
    if (count > WireFormat.MAX_TIMINGS) {
      throw new WireFormatException(Kind.OVERSIZED, count + " timings, limit " + WireFormat.MAX_TIMINGS);
    }
    String[] names = new String[count];
    double[] millis = new double[count];
    for (int i = 0; i < count; i++) {
      names[i] = in.name("timing name", WireFormat.MAX_TIMING_NAME_BYTES);
      millis[i] = in.buf(8, "timing " + names[i]).getDouble();
    }
    if (in.b.hasRemaining()) {
      throw new WireFormatException(
          Kind.TRAILING_BYTES, in.b.remaining() + " bytes after the timings");
    }
    List<PoseReply.Timing> timings = new ArrayList<>(count);
    for (int i = 0; i < count; i++) {
      timings.add(new PoseReply.Timing(names[i], millis[i]));
    }
    return new PoseReply(session, step, sequence, pose, covariance, timings);
  }

  private static MapReply decodeMapBody(Body in, String session) throws WireFormatException {
    long step = in.buf(8 + 8 + 24, "map fields").getLong();
    long width = in.b.getInt() & 0xFFFFFFFFL;
    long height = in.b.getInt() & 0xFFFFFFFFL;
    double resolution = in.b.getDouble();
    double originX = in.b.getDouble();
    double originY = in.b.getDouble();
    if (width > WireFormat.MAX_CELLS || height > WireFormat.MAX_CELLS || width * height > WireFormat.MAX_CELLS) {
      throw new WireFormatException(
          Kind.OVERSIZED, "map " + width + "x" + height + " exceeds " + WireFormat.MAX_CELLS + " cells");
    }
    if (in.b.remaining() != width * height) {
      throw new WireFormatException(
          Kind.INCONSISTENT_CELL_COUNT,
          "map " + width + "x" + height + " needs " + width * height + " cell bytes, body has " + in.b.remaining());
    }
    byte[] cells = new byte[(int) (width * height)];
    in.b.get(cells);
    OccupancyMap map = new OccupancyMap((int) width, (int) height, resolution, originX, originY, cells);
    return new MapReply(session, step, map);
  }

  private static TrajectoryReply decodeTrajectoryBody(Body in, String session)
      throws WireFormatException {
    long step = in.buf(8 + 4, "trajectory fields").getLong();
    long n = in.b.getInt() & 0xFFFFFFFFL;
    if (n > WireFormat.MAX_TRAJECTORY_POSES) {
      throw new WireFormatException(
          Kind.OVERSIZED, n + " trajectory poses, limit " + WireFormat.MAX_TRAJECTORY_POSES);
    }
    if (in.b.remaining() != WireFormat.TRAJECTORY_POSE_BYTES * n) {
      throw new WireFormatException(
          Kind.INCONSISTENT_POSE_COUNT,
          "pose count " + n + " needs " + WireFormat.TRAJECTORY_POSE_BYTES * n
              + " bytes of poses, body has " + in.b.remaining());
    }
    long[] sequences = new long[(int) n];
    Pose2D[] poses = new Pose2D[(int) n];
    for (int i = 0; i < n; i++) {
      sequences[i] = in.b.getLong();
      poses[i] = in.pose();
    }
    return new TrajectoryReply(session, step, sequences, poses);
  }

  /** A body being read field by field; a field past its end is {@code truncated}. */
  private static final class Body {
    final ByteBuffer b;

    Body(ByteBuffer b) {
      this.b = b;
    }

    /** Ensures the next {@code n} bytes exist and returns the buffer to read them from. */
    ByteBuffer buf(int n, String field) throws WireFormatException {
      if (b.remaining() < n) {
        throw new WireFormatException(
            Kind.TRUNCATED, "body of " + b.limit() + " bytes ends inside " + field);
      }
      return b;
    }

    String name(String what, int limit) throws WireFormatException {
      int n = buf(1, what + " length").get() & 0xFF;
      if (n > limit) {
        throw new WireFormatException(Kind.OVERSIZED, what + " has " + n + " bytes, limit " + limit);
      }
      ByteBuffer raw = buf(n, what).slice().limit(n);
      b.position(b.position() + n);
      try {
        CharBuffer chars = StandardCharsets.UTF_8.newDecoder().decode(raw);
        return chars.toString();
      } catch (CharacterCodingException e) {
        throw new WireFormatException(Kind.BAD_UTF8, what + " is not UTF-8");
      }
    }

    Pose2D pose() {
      return new Pose2D(b.getDouble(), b.getDouble(), b.getDouble());
    }
  }
}
