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
    if (message instanceof MapChanges c) {
      return encodeChanges(c);
    }
    if (message instanceof MapAck a) {
      return encodeAck(a);
    }
    if (message instanceof ScanRefusal r) {
      return encodeRefusal(r);
    }
    return encodeTrajectory((TrajectoryReply) message);
  }

  private static byte[] encodeScan(ScanFrame s) {
    LaserReading r = s.reading();
    LaserParams l = r.laser();
    byte[] session = utf8(s.session());
    ByteBuffer b = frame(WireFormat.VERSION_1, WireFormat.TYPE_SCAN, 1 + session.length + 8 + 8 * 11 + 4 + 4 * l.beamCount());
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
        frame(WireFormat.VERSION_1, WireFormat.TYPE_POSE_REPLY, 1 + session.length + 16 + 8 * 12 + 2 + timingBytes);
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

  /** Bytes of the map reply's common fields after the session: step, size, resolution, origin, form. */
  private static final int MAP_FIELDS = 8 + 8 + 24 + 1;

  private static byte[] encodeMap(MapReply m) {
    OccupancyMap map = m.map();
    byte[] session = utf8(m.session());
    ByteBuffer b = frame(WireFormat.VERSION, WireFormat.TYPE_MAP_REPLY,
        1 + session.length + MAP_FIELDS + map.cells().length);
    putName(b, session);
    putMapFields(b, m.step(), map.width(), map.height(), map.resolution(), map.originX(),
        map.originY(), WireFormat.MAP_WHOLE);
    b.put(map.cells());
    return b.array();
  }

  private static byte[] encodeChanges(MapChanges c) {
    byte[] session = utf8(c.session());
    long body = 1 + session.length + MAP_FIELDS + 8 + 8 + 4 + MapDiff.patchBytes(c);
    if (WireFormat.HEADER_SIZE + body > WireFormat.MAX_FRAME_BYTES) {
      throw new IllegalArgumentException("map changes of " + body + " bytes exceed a frame");
    }
    ByteBuffer b = frame(WireFormat.VERSION, WireFormat.TYPE_MAP_REPLY, (int) body);
    putName(b, session);
    putMapFields(b, c.step(), c.width(), c.height(), c.resolution(), c.originX(), c.originY(),
        WireFormat.MAP_CHANGES);
    b.putLong(c.baseStep()).putInt(c.baseColumn()).putInt(c.baseRow());
    b.putInt(c.patches().size());
    for (MapPatch p : c.patches()) {
      b.putInt(p.column()).putInt(p.row()).putShort((short) p.width()).putShort((short) p.height());
      b.put(p.cells());
    }
    return b.array();
  }

  private static void putMapFields(ByteBuffer b, long step, int width, int height,
      double resolution, double originX, double originY, int form) {
    b.putLong(step).putInt(width).putInt(height);
    b.putDouble(resolution).putDouble(originX).putDouble(originY);
    b.put((byte) form);
  }

  private static byte[] encodeAck(MapAck a) {
    byte[] session = utf8(a.session());
    ByteBuffer b = frame(WireFormat.VERSION, WireFormat.TYPE_MAP_ACK, 1 + session.length + 8 + 1);
    putName(b, session);
    b.putLong(a.step()).put((byte) (a.wholeRequested() ? 1 : 0));
    return b.array();
  }

  private static byte[] encodeRefusal(ScanRefusal r) {
    byte[] session = utf8(r.session());
    byte[] detail = utf8(r.detail());
    ByteBuffer b = frame(WireFormat.VERSION, WireFormat.TYPE_SCAN_REFUSAL,
        1 + session.length + 8 + 1 + 1 + detail.length);
    putName(b, session);
    b.putLong(r.sequence()).put((byte) r.reason().code());
    putName(b, detail);
    return b.array();
  }

  private static byte[] encodeTrajectory(TrajectoryReply t) {
    byte[] session = utf8(t.session());
    int n = t.size();
    int body = 1 + session.length + 8 + 4 + WireFormat.TRAJECTORY_POSE_BYTES * n;
    ByteBuffer b = t.settled()
        ? frame(WireFormat.VERSION, WireFormat.TYPE_SETTLED_TRAJECTORY_REPLY, body)
        : frame(WireFormat.VERSION_1, WireFormat.TYPE_TRAJECTORY_REPLY, body);
    putName(b, session);
    b.putLong(t.step()).putInt(n);
    for (int i = 0; i < n; i++) {
      b.putLong(t.sequence(i));
      putPose(b, t.pose(i));
    }
    return b.array();
  }

  /** A frame of {@code version}: the oldest whose layout the message follows. */
  private static ByteBuffer frame(int version, int type, int bodyLength) {
    ByteBuffer b =
        ByteBuffer.allocate(WireFormat.HEADER_SIZE + bodyLength).order(ByteOrder.LITTLE_ENDIAN);
    b.put(WireFormat.MAGIC).putShort((short) version).putShort((short) type);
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
    int version = b.getShort(4) & 0xFFFF;
    int type = b.getShort(6) & 0xFFFF;
    ByteBuffer body = b.position(WireFormat.HEADER_SIZE).slice().order(ByteOrder.LITTLE_ENDIAN);
    Body in = new Body(body);
    String session = in.name("session", WireFormat.MAX_SESSION_BYTES);
    try {
      return switch (type) {
        case WireFormat.TYPE_SCAN -> decodeScanBody(in, session);
        case WireFormat.TYPE_POSE_REPLY -> decodePoseBody(in, session);
        case WireFormat.TYPE_MAP_REPLY -> version == WireFormat.VERSION_1
            ? decodeMapBodyV1(in, session) : decodeMapBody(in, session);
        case WireFormat.TYPE_MAP_ACK -> decodeAckBody(in, session);
        case WireFormat.TYPE_SCAN_REFUSAL -> decodeRefusalBody(in, session);
        case WireFormat.TYPE_TRAJECTORY_REPLY -> decodeTrajectoryBody(in, session, false);
        default -> decodeTrajectoryBody(in, session, true);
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
    if (version < WireFormat.VERSION_1 || version > WireFormat.VERSION) {
      throw new WireFormatException(Kind.UNKNOWN_VERSION,
          "version " + version + ", this reader knows " + WireFormat.VERSION_1 + " to " + WireFormat.VERSION);
    }
    int type = b.getShort(p + 6) & 0xFFFF;
    int lastType =
        version == WireFormat.VERSION_1
            ? WireFormat.TYPE_TRAJECTORY_REPLY : WireFormat.TYPE_SETTLED_TRAJECTORY_REPLY;
    if (type < WireFormat.TYPE_SCAN || type > lastType) {
      throw new WireFormatException(Kind.UNKNOWN_TYPE, "message type " + type + " in version " + version);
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

  /** Version 1: the common fields without a form byte, then every cell. */
  private static MapReply decodeMapBodyV1(Body in, String session) throws WireFormatException {
    MapFields f = mapFields(in, false);
    return wholeMap(in, session, f);
  }

  private static WireMessage decodeMapBody(Body in, String session) throws WireFormatException {
    MapFields f = mapFields(in, true);
    if (f.form == WireFormat.MAP_WHOLE) {
      return wholeMap(in, session, f);
    }
    long baseStep = in.buf(8 + 8 + 4, "map changes fields").getLong();
    int baseColumn = in.b.getInt();
    int baseRow = in.b.getInt();
    long count = in.b.getInt() & 0xFFFFFFFFL;
    List<MapPatch> patches = new ArrayList<>();
    for (long k = 0; k < count; k++) {
      ByteBuffer h = in.buf(MapDiff.PATCH_HEADER_BYTES, "patch " + k);
      long column = h.getInt() & 0xFFFFFFFFL;
      long row = h.getInt() & 0xFFFFFFFFL;
      int pw = h.getShort() & 0xFFFF;
      int ph = h.getShort() & 0xFFFF;
      if (column + pw > f.width || row + ph > f.height) {
        throw new WireFormatException(Kind.INVALID_VALUE, "patch " + k + " at (" + column + ", "
            + row + ") of " + pw + "x" + ph + " leaves the " + f.width + "x" + f.height + " map");
      }
      byte[] cells = new byte[pw * ph];
      in.buf(cells.length, "cells of patch " + k).get(cells);
      patches.add(new MapPatch((int) column, (int) row, pw, ph, cells));
    }
    if (in.b.hasRemaining()) {
      throw new WireFormatException(Kind.TRAILING_BYTES, in.b.remaining() + " bytes after the patches");
    }
    return new MapChanges(session, f.step, baseStep, (int) f.width, (int) f.height, f.resolution,
        f.originX, f.originY, baseColumn, baseRow, patches);
  }

  private record MapFields(long step, long width, long height, double resolution, double originX,
      double originY, int form) {}

  private static MapFields mapFields(Body in, boolean withForm) throws WireFormatException {
    long step = in.buf(8 + 8 + 24 + (withForm ? 1 : 0), "map fields").getLong();
    long width = in.b.getInt() & 0xFFFFFFFFL;
    long height = in.b.getInt() & 0xFFFFFFFFL;
    double resolution = in.b.getDouble();
    double originX = in.b.getDouble();
    double originY = in.b.getDouble();
    int form = withForm ? in.b.get() & 0xFF : WireFormat.MAP_WHOLE;
    if (width > WireFormat.MAX_CELLS || height > WireFormat.MAX_CELLS || width * height > WireFormat.MAX_CELLS) {
      throw new WireFormatException(
          Kind.OVERSIZED, "map " + width + "x" + height + " exceeds " + WireFormat.MAX_CELLS + " cells");
    }
    if (form != WireFormat.MAP_WHOLE && form != WireFormat.MAP_CHANGES) {
      throw new WireFormatException(Kind.INVALID_VALUE, "map form " + form);
    }
    return new MapFields(step, width, height, resolution, originX, originY, form);
  }

  private static MapReply wholeMap(Body in, String session, MapFields f) throws WireFormatException {
    long width = f.width;
    long height = f.height;
    if (in.b.remaining() != width * height) {
      throw new WireFormatException(
          Kind.INCONSISTENT_CELL_COUNT,
          "map " + width + "x" + height + " needs " + width * height + " cell bytes, body has " + in.b.remaining());
    }
    byte[] cells = new byte[(int) (width * height)];
    in.b.get(cells);
    OccupancyMap map =
        new OccupancyMap((int) width, (int) height, f.resolution, f.originX, f.originY, cells);
    return new MapReply(session, f.step, map);
  }

  private static MapAck decodeAckBody(Body in, String session) throws WireFormatException {
    long step = in.buf(8 + 1, "map ack fields").getLong();
    int whole = in.b.get() & 0xFF;
    if (in.b.hasRemaining()) {
      throw new WireFormatException(Kind.TRAILING_BYTES, in.b.remaining() + " bytes after the map ack");
    }
    if (whole > 1) {
      throw new WireFormatException(Kind.INVALID_VALUE, "map ack flag " + whole);
    }
    return new MapAck(session, step, whole == 1);
  }

  private static ScanRefusal decodeRefusalBody(Body in, String session) throws WireFormatException {
    long sequence = in.buf(8 + 1, "refusal fields").getLong();
    int reason = in.b.get() & 0xFF;
    String detail = in.name("refusal detail", WireFormat.MAX_REFUSAL_DETAIL_BYTES);
    if (in.b.hasRemaining()) {
      throw new WireFormatException(Kind.TRAILING_BYTES, in.b.remaining() + " bytes after the refusal");
    }
    // the rules (reason, detail, sequence) as the record checks them: invalid_value
    return new ScanRefusal(session, sequence, ScanRefusal.Reason.of(reason), detail);
  }

  private static TrajectoryReply decodeTrajectoryBody(Body in, String session, boolean settled)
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
    return new TrajectoryReply(session, step, sequences, poses, settled);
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
