package org.stormslam.topology.kryo;

import static org.junit.jupiter.api.Assertions.assertArrayEquals;

import com.code_intelligence.jazzer.junit.FuzzTest;
import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import java.util.List;
import java.util.stream.Stream;
import org.junit.jupiter.api.Timeout;
import org.junit.jupiter.params.provider.MethodSource;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.filter.TrajectoryNode;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.OccupancyMap;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.PoseReply;
import org.stormslam.core.wire.PoseReply.Timing;
import org.stormslam.core.wire.ScanRefusal;
import org.stormslam.core.wire.TrajectoryReply;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.BestPathMessage;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;
import org.stormslam.topology.messages.RejoinMessage;
import org.stormslam.topology.messages.RewindMessage;
import org.stormslam.topology.messages.StepOutcome;
import org.stormslam.topology.messages.TaskCheckpoint;
import org.stormslam.topology.messages.TaskStepReport;

/**
 * Fuzz targets of Kryo deserialization: bytes from the broker (and from the checkpoint store)
 * are untrusted. Any payload either decodes, to a message whose encoding decodes and encodes to
 * itself, or is refused with a {@link KryoException} — the refusal the bolts count as
 * "undecodable"; any other exception, a hang or an allocation out of proportion to the payload is
 * a finding. Seeds: an encoding of every registered type ({@link #everyRegisteredType}) and the
 * regression inputs of earlier findings in src/test/resources/.../SlamKryoFuzzTestInputs/.
 */
@Timeout(60)
class SlamKryoFuzzTest {

  private static final Kryo KRYO = SlamKryo.create();

  @MethodSource("everyRegisteredType")
  @FuzzTest
  void anyPayload(byte[] bytes) {
    decodeOrRefuse(bytes, Object.class);
  }

  /**
   * The first byte chooses a registered type (a class id of one byte, as Kryo writes ids below
   * 126, chooses its own type), which is decoded from the bytes after it: every serializer's
   * reading of a body, without having to guess an id first.
   */
  @MethodSource("everyRegisteredType")
  @FuzzTest
  void anyBodyOfARegisteredType(byte[] bytes) {
    if (bytes.length == 0) {
      return;
    }
    List<SlamKryo.Registration> all = SlamKryo.REGISTRATIONS;
    SlamKryo.Registration r = all.get(Math.floorMod(bytes[0] - SlamKryo.KRYO_ID_SHIFT - SlamKryo.FIRST_ID,
        all.size()));
    byte[] payload = bytes.clone();
    payload[0] = (byte) (r.id() + SlamKryo.KRYO_ID_SHIFT);
    decodeOrRefuse(payload, r.type());
  }

  /** One small message of each registered type, encoded: the seeds of both targets. */
  static Stream<byte[]> everyRegisteredType() {
    Pose2D pose = new Pose2D(1, -2, 0.5);
    LaserParams laser = new LaserParams(3, -1, 1, 0.1, 10, Pose2D.ZERO);
    LaserReading reading = new LaserReading(7.5, pose, laser, new float[] {1, Float.NaN, 9.5f});
    ParticleValue value = new ParticleValue(1, pose, -2, -3, new TrajectoryNode(null, 4, 7.5, pose));
    PatchedGrid grid = new PatchedGrid(0.05, -1, -1, 1, 1);
    grid.addHit(2, 3, 0.1, 0.15, new PatchIds(1));
    PlacedPatch placed = grid.export().get(0);
    long[] ids = {placed.patch().id()};
    ParticleValuesMessage values = new ParticleValuesMessage("s", 2, 0, List.of(value));
    MapTransferMessage transfer = new MapTransferMessage("s", 2, 1, 1, List.of(placed), ids);
    List<Object> messages = List.of(pose, laser, reading, value, placed.patch(), placed,
        new ReadingMessage("s", 2, 9, reading, Pose2D.ZERO, pose),
        values,
        new AssignmentMessage("s", 2, new int[] {1, 0}, new int[] {0, 0}, List.of(ids, ids)),
        transfer,
        new ReadyMessage("s", 2, 1, 0.5, 10, false),
        new TaskStepReport("s", 2, 0, List.of(value), List.of(ids), 5, 1, 1, 2, 0),
        new StepOutcome("s", 2, pose, new double[9], List.of(new Timing("t", 1)), new int[] {0}),
        new BestPathMessage("s", 2, 0, new int[] {9}, new double[] {7.5}, new Pose2D[] {pose}),
        new PoseReply("s", 2, 9, pose, new double[9], List.of()),
        new MapReply("s", 2, new OccupancyMap(1, 1, 0.05, 0, 0, new byte[] {OccupancyMap.FREE})),
        new TrajectoryReply("s", 2, new long[] {9}, new Pose2D[] {pose}),
        new RewindMessage(7, "s", 2, 1, new int[] {0, 1}),
        new TaskCheckpoint(values, List.of(transfer)),
        new RejoinMessage("s", RejoinMessage.scanMatcher(1)),
        new ScanRefusal("s", 9, ScanRefusal.Reason.BEAM_COUNT, "3 beams, the session's 4"));
    return messages.stream().map(m -> SlamKryo.encode(KRYO, m));
  }

  private static void decodeOrRefuse(byte[] bytes, Class<?> type) {
    Object message;
    try {
      message = SlamKryo.decode(KRYO, bytes, type);
    } catch (KryoException refused) {
      return;
    }
    byte[] encoded = SlamKryo.encode(KRYO, message);
    assertArrayEquals(encoded, SlamKryo.encode(KRYO, SlamKryo.decode(KRYO, encoded, type)),
        "a decoded message re-encodes to a payload that decodes to the same message");
  }
}
