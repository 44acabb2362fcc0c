package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;

/** Three doubles, bit-exact. */
public final class Pose2DSerializer extends Serializer<Pose2D> {

  public Pose2DSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, Pose2D p) {
    out.writeDouble(p.x());
    out.writeDouble(p.y());
    out.writeDouble(p.theta());
  }

  @Override
  public Pose2D read(Kryo kryo, Input in, Class<? extends Pose2D> type) {
    return new Pose2D(in.readDouble(), in.readDouble(), in.readDouble());
  }
}
