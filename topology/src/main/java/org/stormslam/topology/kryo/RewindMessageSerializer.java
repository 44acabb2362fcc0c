package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.topology.messages.RewindMessage;

public final class RewindMessageSerializer extends Serializer<RewindMessage> {

  public RewindMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, RewindMessage m) {
    out.writeLong(m.id());
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.abortedStep(), true);
    // −1 (the session's start) is the one negative value
    out.writeVarLong(m.toStep() + 1, true);
    int[] live = m.liveTasks();
    Limits.writeLength(out, live.length);
    out.writeInts(live, 0, live.length, true);
  }

  @Override
  public RewindMessage read(Kryo kryo, Input in, Class<? extends RewindMessage> type) {
    long id = in.readLong();
    String session = Limits.readSession(in);
    long aborted = in.readVarLong(true);
    long to = in.readVarLong(true) - 1;
    int[] live = in.readInts(Limits.readLength(in, Limits.MAX_ELEMENTS, "live tasks"), true);
    return Limits.validated("rewind message", () -> new RewindMessage(id, session, aborted, to, live));
  }
}
