package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserReading;
import org.stormslam.topology.messages.ReadingMessage;

public final class ReadingMessageSerializer extends Serializer<ReadingMessage> {

  public ReadingMessageSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, ReadingMessage m) {
    Limits.writeSession(out, m.session());
    out.writeVarLong(m.step(), true);
    out.writeVarInt(m.readingIndex(), true);
    kryo.writeObject(out, m.reading());
    kryo.writeObject(out, m.previousOdometry());
    kryo.writeObject(out, m.motionNoise());
  }

  @Override
  public ReadingMessage read(Kryo kryo, Input in, Class<? extends ReadingMessage> type) {
    String session = Limits.readSession(in);
    long step = in.readVarLong(true);
    int readingIndex = in.readVarInt(true);
    LaserReading reading = kryo.readObject(in, LaserReading.class);
    Pose2D previous = kryo.readObject(in, Pose2D.class);
    Pose2D noise = kryo.readObject(in, Pose2D.class);
    return Limits.validated("reading message",
        () -> new ReadingMessage(session, step, readingIndex, reading, previous, noise));
  }
}
