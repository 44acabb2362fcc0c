package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;

/** The laser geometry; decoding re-runs its validation (beam count ≤ MAX_BEAMS, limits). */
public final class LaserParamsSerializer extends Serializer<LaserParams> {

  public LaserParamsSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, LaserParams p) {
    out.writeVarInt(p.beamCount(), true);
    out.writeDouble(p.angleMin());
    out.writeDouble(p.angleIncrement());
    out.writeDouble(p.rangeMin());
    out.writeDouble(p.rangeMax());
    kryo.writeObject(out, p.mounting());
  }

  @Override
  public LaserParams read(Kryo kryo, Input in, Class<? extends LaserParams> type) {
    int beams = in.readVarInt(true);
    double angleMin = in.readDouble();
    double angleIncrement = in.readDouble();
    double rangeMin = in.readDouble();
    double rangeMax = in.readDouble();
    Pose2D mounting = kryo.readObject(in, Pose2D.class);
    return Limits.validated("laser parameters",
        () -> new LaserParams(beams, angleMin, angleIncrement, rangeMin, rangeMax, mounting));
  }
}
