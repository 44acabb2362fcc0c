package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.List;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.core.wire.MapReply;
import org.stormslam.core.wire.PoseReply;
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
 * The Kryo of the topology: registration required, every type with an explicit serializer and
 * a fixed id (so that every process agrees on the ids whatever the registration order), no
 * references, no Java-serialization fallback. A Kryo is not thread-safe: one per thread.
 */
public final class SlamKryo {

  /** Ids below this are Kryo's own defaults (primitives, String). */
  public static final int FIRST_ID = 100;
  /** The last registered id; ids FIRST_ID … LAST_ID are all taken. */
  public static final int LAST_ID = 120;

  /** Largest encoded message: the bound of the output buffer. */
  public static final int MAX_MESSAGE_BYTES = 256 << 20;

  private SlamKryo() {}

  /** A registered type, its serializer class and its fixed id. */
  public record Registration(Class<?> type, Class<? extends Serializer<?>> serializer, int id) {}

  /** Every type that crosses a process boundary, in id order: the one list of the wire types. */
  public static final List<Registration> REGISTRATIONS = List.of(
      new Registration(Pose2D.class, Pose2DSerializer.class, 100),
      new Registration(LaserParams.class, LaserParamsSerializer.class, 101),
      new Registration(LaserReading.class, LaserReadingSerializer.class, 102),
      new Registration(ParticleValue.class, ParticleValueSerializer.class, 103),
      new Registration(Patch.class, PatchSerializer.class, 104),
      new Registration(PlacedPatch.class, PlacedPatchSerializer.class, 105),
      new Registration(ReadingMessage.class, ReadingMessageSerializer.class, 106),
      new Registration(ParticleValuesMessage.class, ParticleValuesMessageSerializer.class, 107),
      new Registration(AssignmentMessage.class, AssignmentMessageSerializer.class, 108),
      new Registration(MapTransferMessage.class, MapTransferMessageSerializer.class, 109),
      new Registration(ReadyMessage.class, ReadyMessageSerializer.class, 110),
      new Registration(TaskStepReport.class, TaskStepReportSerializer.class, 111),
      new Registration(StepOutcome.class, StepOutcomeSerializer.class, 112),
      new Registration(BestPathMessage.class, BestPathMessageSerializer.class, 113),
      new Registration(PoseReply.class, WireMessageSerializer.class, 114),
      new Registration(MapReply.class, WireMessageSerializer.class, 115),
      new Registration(TrajectoryReply.class, WireMessageSerializer.class, 116),
      new Registration(RewindMessage.class, RewindMessageSerializer.class, 117),
      new Registration(TaskCheckpoint.class, TaskCheckpointSerializer.class, 118),
      new Registration(RejoinMessage.class, RejoinMessageSerializer.class, 119),
      new Registration(ScanRefusal.class, WireMessageSerializer.class, 120));

  /** Kryo writes a class id as the varint of id + 2 (0 is null, 1 a class by name). */
  static final int KRYO_ID_SHIFT = 2;

  public static Kryo create() {
    Kryo kryo = new Kryo();
    kryo.setRegistrationRequired(true);
    kryo.setReferences(false);
    for (Registration r : REGISTRATIONS) {
      try {
        kryo.register(r.type(), r.serializer().getDeclaredConstructor().newInstance(), r.id());
      } catch (ReflectiveOperationException e) {
        throw new IllegalStateException("serializer " + r.serializer() + " cannot be created", e);
      }
    }
    return kryo;
  }

  /** Bytes of a registered object, its class id first (the broker payload format). */
  public static byte[] encode(Kryo kryo, Object message) {
    Output out = new Output(4096, MAX_MESSAGE_BYTES);
    kryo.writeClassAndObject(out, message);
    return out.toBytes();
  }

  /**
   * The object encoded in {@code bytes}, which must be exactly one message of type
   * {@code type}; anything else (truncated, trailing bytes, another type, an unregistered id)
   * is a {@link KryoException}.
   */
  public static <T> T decode(Kryo kryo, byte[] bytes, Class<T> type) {
    Input in = new Input(bytes);
    // Only our ids may start a payload (found by SlamKryoFuzzTest): Kryo would resolve a class
    // named in the payload and then throw an IllegalArgumentException, and its own String
    // reader (id 1) trusts its length: a StringIndexOutOfBoundsException or an OutOfMemoryError
    int classId = in.readVarInt(true) - KRYO_ID_SHIFT;
    if (classId < FIRST_ID || classId > LAST_ID) {
      throw new KryoException("class id " + classId + " is not a message type");
    }
    in.setPosition(0);
    Object o;
    try {
      o = kryo.readClassAndObject(in);
    } catch (KryoException e) {
      throw e;
    } catch (RuntimeException e) {
      // the callers count KryoExceptions as undecodable: no other exception may escape
      throw new KryoException("undecodable payload: " + e, e);
    }
    if (in.position() != bytes.length) {
      throw new KryoException((bytes.length - in.position()) + " trailing bytes after a message");
    }
    if (!type.isInstance(o)) {
      throw new KryoException("expected " + type.getSimpleName() + ", got "
          + (o == null ? "null" : o.getClass().getSimpleName()));
    }
    return type.cast(o);
  }
}
