package org.stormslam.core.wire;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;
import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertNotEquals;
import static org.junit.jupiter.api.Assertions.assertNotSame;
import static org.junit.jupiter.api.Assertions.assertThrows;
import static org.junit.jupiter.api.Assertions.assertTrue;

import java.util.Arrays;
import java.util.List;
import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

class WireCodecTest {

  private static ScanFrame scan(float... ranges) {
    LaserParams laser = new LaserParams(ranges.length, -1.0, 0.01, 0.0, 30.0, new Pose2D(0.2, 0, Math.PI));
    return new ScanFrame("s", 5, new LaserReading(1.25, new Pose2D(1, -2, 0.5), laser, ranges));
  }

  @Test
  void scanRoundTripKeepsEveryBit() throws Exception {
    float[] ranges = {Float.NaN, Float.POSITIVE_INFINITY, -0.0f, Float.MIN_VALUE, 3.5f};
    ScanFrame back = WireCodec.decodeScan(WireCodec.encode(scan(ranges)));
    assertEquals(5, back.sequence());
    assertEquals(new Pose2D(0.2, 0, Math.PI), back.reading().laser().mounting());
    for (int i = 0; i < ranges.length; i++) {
      assertEquals(Float.floatToRawIntBits(ranges[i]), Float.floatToRawIntBits(back.reading().ranges()[i]));
    }
  }

  @Test
  void poseAndMapRoundTrip() throws Exception {
    PoseReply p = new PoseReply("s", 1, 2, new Pose2D(1, 2, 3), new double[9],
        List.of(new PoseReply.Timing("compute", 1.5)));
    PoseReply q = (PoseReply) WireCodec.decode(WireCodec.encode(p));
    assertEquals(p.timings(), q.timings());
    assertArrayEquals(p.covariance(), q.covariance());
    MapReply m = new MapReply("s", 3, new OccupancyMap(2, 1, 0.05, -1, 2, new byte[] {-1, 100}));
    MapReply n = (MapReply) WireCodec.decode(WireCodec.encode(m));
    assertArrayEquals(m.map().cells(), n.map().cells());
    assertEquals(-1.0, n.map().originX());
  }

  @Test
  void mapChangesAndAcknowledgementsRoundTrip() throws Exception {
    MapChanges c = new MapChanges("s", 9, 4, 40, 30, 0.05, -1.5, 2.25, -3, 7, List.of(
        new MapPatch(0, 0, 2, 1, new byte[] {-1, 100}), new MapPatch(39, 29, 1, 1, new byte[] {0})));
    byte[] frame = WireCodec.encode(c);
    assertEquals(WireFormat.VERSION, frame[4]);
    assertEquals(c, WireCodec.decode(frame));
    MapAck a = new MapAck("s", 9, true);
    assertEquals(a, WireCodec.decode(WireCodec.encode(a)));
  }

  @Test
  void aRefusalRoundTripsAsVersionTwo() throws Exception {
    ScanRefusal r = new ScanRefusal("s", 150, ScanRefusal.Reason.MAP_EXTENT,
        "odometry (0, 1e7) lies outside the map's extent, θ …");
    byte[] frame = WireCodec.encode(r);
    assertEquals(WireFormat.VERSION, frame[4]);
    assertEquals(WireFormat.TYPE_SCAN_REFUSAL, frame[6]);
    assertEquals(r, WireCodec.decode(frame));
  }

  @Test
  void aRefusalsDetailIsMadeFitForOneLineOfTheWire() {
    ScanRefusal r = ScanRefusal.of("s", 1, ScanRefusal.Reason.BEAM_COUNT, "two\nlines\u001b[2J");
    assertEquals("two lines [2J", r.detail());
    // 127 two-byte characters are 254 bytes: the 128th would pass the limit of 255
    ScanRefusal cut = ScanRefusal.of("s", 1, ScanRefusal.Reason.BEAM_COUNT, "θ".repeat(200));
    assertEquals("θ".repeat(127), cut.detail());
    assertEquals("beam_count", ScanRefusal.of("s", 1, ScanRefusal.Reason.BEAM_COUNT, "").detail());
    assertThrows(IllegalArgumentException.class,
        () -> new ScanRefusal("s", 1, ScanRefusal.Reason.BEAM_COUNT, "a\tb"));
    assertThrows(IllegalArgumentException.class,
        () -> new ScanRefusal("s", 1, ScanRefusal.Reason.BEAM_COUNT, "a\u009bb"));
    assertThrows(IllegalArgumentException.class,
        () -> new ScanRefusal("s", 1, ScanRefusal.Reason.BEAM_COUNT, "x".repeat(256)));
    assertThrows(IllegalArgumentException.class, () -> ScanRefusal.Reason.of(4));
  }

  @Test
  void unchangedLayoutsAreStillWrittenAsVersionOne() {
    assertEquals(WireFormat.VERSION_1, WireCodec.encode(scan(1f))[4]);
    assertEquals(WireFormat.VERSION, WireCodec.encode(
        new MapReply("s", 3, new OccupancyMap(1, 1, 0.05, 0, 0, new byte[] {0})))[4]);
  }

  private static TrajectoryReply trajectory(long[] sequences, Pose2D... poses) {
    return new TrajectoryReply("s", 7, sequences, poses);
  }

  @Test
  void trajectoryRoundTripKeepsEveryBit() throws Exception {
    TrajectoryReply t =
        trajectory(new long[] {0, 3, Long.MAX_VALUE},
            new Pose2D(1, -0.0, Math.PI), new Pose2D(Double.MIN_VALUE, 2, -Math.PI), Pose2D.ZERO);
    byte[] frame = WireCodec.encode(t);
    assertEquals(WireFormat.HEADER_SIZE + 2 + 8 + 4 + 3 * WireFormat.TRAJECTORY_POSE_BYTES, frame.length);
    TrajectoryReply back = (TrajectoryReply) WireCodec.decode(frame);
    assertEquals(t, back);
    assertEquals(Double.doubleToRawLongBits(-0.0), Double.doubleToRawLongBits(back.pose(0).y()));
    assertEquals(Long.MAX_VALUE, back.sequence(2));
    assertEquals(0, ((TrajectoryReply) WireCodec.decode(WireCodec.encode(trajectory(new long[0])))).size());
  }

  @Test
  void aSettledTrajectoryTravelsAsTypeSevenInVersionTwoWithTheSameBody() throws Exception {
    Pose2D[] poses = {new Pose2D(1, 2, 0.5), new Pose2D(3, 4, -0.5)};
    TrajectoryReply settled = new TrajectoryReply("s", 7, new long[] {0, 3}, poses, true);
    byte[] frame = WireCodec.encode(settled);
    byte[] provisional = WireCodec.encode(trajectory(new long[] {0, 3}, poses));
    assertEquals(WireFormat.VERSION, frame[4]);
    assertEquals(WireFormat.TYPE_SETTLED_TRAJECTORY_REPLY, frame[6]);
    assertEquals(WireFormat.VERSION_1, provisional[4]);
    assertArrayEquals(Arrays.copyOfRange(provisional, 8, provisional.length),
        Arrays.copyOfRange(frame, 8, frame.length));
    TrajectoryReply back = (TrajectoryReply) WireCodec.decode(frame);
    assertEquals(settled, back);
    assertTrue(back.settled());
    assertNotEquals(back, WireCodec.decode(provisional));
  }

  @Test
  void trajectoryKeepsItsOwnCopies() {
    long[] sequences = {1, 2};
    Pose2D[] poses = {Pose2D.ZERO, new Pose2D(1, 0, 0)};
    TrajectoryReply t = trajectory(sequences, poses);
    sequences[0] = 5;
    poses[0] = new Pose2D(9, 9, 9);
    t.sequences()[1] = 7;
    t.poses()[1] = null;
    assertArrayEquals(new long[] {1, 2}, t.sequences());
    assertArrayEquals(new Pose2D[] {Pose2D.ZERO, new Pose2D(1, 0, 0)}, t.poses());
    assertNotSame(t.poses(), t.poses());
  }

  @Test
  void invalidTrajectoriesAreRefusedBeforeEncoding() {
    Pose2D p = Pose2D.ZERO;
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {1, 1}, p, p));
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {2, 1}, p, p));
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {-1}, p));
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {1, 2}, p));
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {1}, new Pose2D(0, Double.NaN, 0)));
    assertThrows(IllegalArgumentException.class, () -> trajectory(new long[] {1}, (Pose2D) null));
    assertThrows(IllegalArgumentException.class, () -> new TrajectoryReply("", 0, new long[0], new Pose2D[0]));
    assertThrows(IllegalArgumentException.class, () -> new TrajectoryReply("s", -1, new long[0], new Pose2D[0]));
  }

  @Test
  void everyTruncationIsRefused() {
    for (WireMessage m : List.of(scan(1f, 2f), trajectory(new long[] {4}, Pose2D.ZERO),
        new ScanRefusal("s", 3, ScanRefusal.Reason.MAP_EXTENT, "far"))) {
      byte[] frame = WireCodec.encode(m);
      for (int cut = 0; cut < frame.length; cut++) {
        byte[] part = Arrays.copyOf(frame, cut);
        WireFormatException e = assertThrows(WireFormatException.class, () -> WireCodec.decode(part));
        assertEquals(WireFormatException.Kind.TRUNCATED, e.kind());
      }
    }
  }

  @Test
  void decodeScanRefusesReplies() {
    byte[] pose = WireCodec.encode(new PoseReply("s", 0, 0, Pose2D.ZERO, new double[9], List.of()));
    WireFormatException e = assertThrows(WireFormatException.class, () -> WireCodec.decodeScan(pose));
    assertEquals(WireFormatException.Kind.UNKNOWN_TYPE, e.kind());
  }
}
