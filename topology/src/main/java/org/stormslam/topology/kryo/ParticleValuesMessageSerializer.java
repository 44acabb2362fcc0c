package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.filter.ParticleValue;
import org.stormslam.topology.messages.ParticleValuesMessage;

public final class ParticleValuesMessageSerializer extends Serializer<ParticleValuesMessage> {

  public ParticleValuesMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, ParticleValuesMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.taskId(), true);
    Limits.writeLength(out, m.values().size());
    for (ParticleValue v : m.values()) {
      kryo.writeObject(out, v);
    }
  }

  @Override
  public ParticleValuesMessage read(
      Kryo kryo, Input in, Class<? extends ParticleValuesMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int taskId = in.readVarInt(true);
    int n = Limits.readLength(in, Limits.MAX_ELEMENTS, "particle values");
    // never trust the length for the allocation: a truncated input fails while reading
    List<ParticleValue> values = new ArrayList<>(Math.min(n, 1024));
    for (int k = 0; k < n; k++) {
      values.add(kryo.readObject(in, ParticleValue.class));
    }
    return Limits.validated("particle values message",
        () -> new ParticleValuesMessage(session, step, taskId, values));
  }
}
