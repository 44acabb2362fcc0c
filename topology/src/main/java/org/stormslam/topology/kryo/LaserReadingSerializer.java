package org.stormslam.topology.kryo;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.Serializer;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.core.sensor.LaserReading;

/**
 * A scan: the ranges' count is the laser's beam count (already validated against MAX_BEAMS when
 * the laser is decoded), so no separate length travels.
 */
public final class LaserReadingSerializer extends Serializer<LaserReading> {

  public LaserReadingSerializer() {
    setImmutable(true);
  }

  @Override
  public void write(Kryo kryo, Output out, LaserReading r) {
    out.writeDouble(r.stamp());
    kryo.writeObject(out, r.odometry());
    kryo.writeObject(out, r.laser());
    out.writeFloats(r.ranges(), 0, r.ranges().length);
  }

  @Override
  public LaserReading read(Kryo kryo, Input in, Class<? extends LaserReading> type) {
    double stamp = in.readDouble();
    Pose2D odometry = kryo.readObject(in, Pose2D.class);
    LaserParams laser = kryo.readObject(in, LaserParams.class);
    float[] ranges = in.readFloats(laser.beamCount());
    return Limits.validated("laser reading", () -> new LaserReading(stamp, odometry, laser, ranges));
  }
}
