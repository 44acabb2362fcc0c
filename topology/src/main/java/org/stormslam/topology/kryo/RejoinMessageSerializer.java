package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.topology.messages.RejoinMessage;

public final class RejoinMessageSerializer extends Serializer<RejoinMessage> {

  public RejoinMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, RejoinMessage m) {
    Limits.writeSession(out, m.session());
    Limits.writeSession(out, m.participant());
  }

  @Override
  public RejoinMessage read(Kryo kryo, Input in, Class<? extends RejoinMessage> type) {
    String session = Limits.readSession(in);
    String participant = Limits.readSession(in);
    return Limits.validated("rejoin message", () -> new RejoinMessage(session, participant));
  }
}
