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
    out.writeDouble(m.exchangeMs());
    out.writeVarLong(m.bytesSent(), true);
    out.writeBoolean(m.completed());
  }

  @Override
  public ReadyMessage read(Kryo kryo, Input in, Class<? extends ReadyMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int taskId = in.readVarInt(true);
    double exchangeMs = in.readDouble();
    long bytes = in.readVarLong(true);
    boolean completed = in.readBoolean();
    return Limits.validated("ready message",
        () -> new ReadyMessage(session, step, taskId, exchangeMs, bytes, completed));
  }
}
