package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.topology.messages.ReadyMessage;

public final class ReadyMessageSerializer extends Serializer<ReadyMessage> {

  public ReadyMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, ReadyMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.taskId(), true);
  }

  @Override
  public ReadyMessage read(Kryo kryo, Input in, Class<? extends ReadyMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int taskId = in.readVarInt(true);
    return Limits.validated("ready message", () -> new ReadyMessage(session, step, taskId));
  }
}
