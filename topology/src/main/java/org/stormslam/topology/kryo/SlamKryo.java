package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.KryoException;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.messages.AssignmentMessage;
import org.stormslam.topology.messages.MapTransferMessage;
import org.stormslam.topology.messages.ParticleValuesMessage;
import org.stormslam.topology.messages.ReadingMessage;
import org.stormslam.topology.messages.ReadyMessage;

/**
 * The Kryo of the topology: registration required, every type with an explicit serializer and
 * a fixed id (so that every process agrees on the ids whatever the registration order), no
 * references, no Java-serialization fallback. A Kryo is not thread-safe: one per thread.
 */
public final class SlamKryo {

  /** Ids below this are Kryo's own defaults (primitives, String). */
  public static final int FIRST_ID = 100;
  /** The last registered id; ids FIRST_ID … LAST_ID are all taken. */
  public static final int LAST_ID = 110;

  /** Largest encoded message: the bound of the output buffer. */
  public static final int MAX_MESSAGE_BYTES = 256 << 20;

  private SlamKryo() {}

  public static Kryo create() {
    Kryo kryo = new Kryo();
    kryo.setRegistrationRequired(true);
    kryo.setReferences(false);
    kryo.register(Pose2D.class, new Pose2DSerializer(), 100);
    kryo.register(LaserParams.class, new LaserParamsSerializer(), 101);
    kryo.register(LaserReading.class, new LaserReadingSerializer(), 102);
    kryo.register(ParticleValue.class, new ParticleValueSerializer(), 103);
    kryo.register(Patch.class, new PatchSerializer(), 104);
    kryo.register(PlacedPatch.class, new PlacedPatchSerializer(), 105);
    kryo.register(ReadingMessage.class, new ReadingMessageSerializer(), 106);
    kryo.register(ParticleValuesMessage.class, new ParticleValuesMessageSerializer(), 107);
    kryo.register(AssignmentMessage.class, new AssignmentMessageSerializer(), 108);
    kryo.register(MapTransferMessage.class, new MapTransferMessageSerializer(), 109);
    kryo.register(ReadyMessage.class, new ReadyMessageSerializer(), 110);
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
    Object o = kryo.readClassAndObject(in);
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
