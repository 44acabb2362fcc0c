package org.stormslam.topology.step;

import com.esotericsoftware.kryo.Kryo;
import com.esotericsoftware.kryo.io.Input;
import com.esotericsoftware.kryo.io.Output;
import java.util.ArrayList;
import java.util.List;
import org.stormslam.core.config.SlamConfig;
import org.stormslam.core.filter.OdometryPairing;
import org.stormslam.core.filter.UpdateGate;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.geometry.StampedPose;
import org.stormslam.core.sensor.LaserParams;
import org.stormslam.topology.kryo.SlamKryo;

/**
 * The dispatcher's state after a checkpoint step (or at the start): what a rewind to that
 * checkpoint goes back to, and what the dispatcher keeps in the store with the checkpoint so
 * that a restarted one goes on from it.
 *
 * @param answeredThrough every scan up to this sequence is answered
 * @param laser the session's laser (its first scan's), or null before the first scan
 */
record DispatchSnapshot(OdometryPairing pairing, UpdateGate gate, int nextReadingIndex, long step,
    Pose2D previousOdometry, Pose2D lastBest, Pose2D lastBestOdometry, double[] lastCovariance,
    long lastStep, long answeredThrough, LaserParams laser) {

  byte[] encode(Kryo kryo) {
    Output out = new Output(512, SlamKryo.MAX_MESSAGE_BYTES);
    List<StampedPose> track = pairing.state();
    out.writeVarInt(track.size(), true);
    for (StampedPose p : track) {
      out.writeDouble(p.stamp());
      kryo.writeObject(out, p.pose());
    }
    UpdateGate.State g = gate.state();
    kryo.writeObjectOrNull(out, g.lastOdometry(), Pose2D.class);
    out.writeDouble(g.lastProcessedStamp());
    out.writeDouble(g.linear());
    out.writeDouble(g.angular());
    out.writeBoolean(g.started());
    out.writeDouble(g.varX());
    out.writeDouble(g.varY());
    out.writeDouble(g.varTheta());
    kryo.writeObject(out, g.noise());
    out.writeDouble(g.stillSince());
    out.writeBoolean(g.stillRanges() != null);
    if (g.stillRanges() != null) {
      out.writeVarInt(g.stillRanges().length, true);
      out.writeFloats(g.stillRanges(), 0, g.stillRanges().length);
    }
    out.writeVarInt(g.stillRepeats(), true);
    out.writeDouble(g.turnGain());
    out.writeDouble(g.processedHeading());
    out.writeDouble(g.reportedTurn());
    out.writeDouble(g.bestHeading());
    out.writeVarInt(nextReadingIndex, true);
    out.writeVarLong(step, true);
    kryo.writeObjectOrNull(out, previousOdometry, Pose2D.class);
    kryo.writeObjectOrNull(out, lastBest, Pose2D.class);
    kryo.writeObjectOrNull(out, lastBestOdometry, Pose2D.class);
    out.writeBoolean(lastCovariance != null);
    if (lastCovariance != null) {
      out.writeVarInt(lastCovariance.length, true);
      out.writeDoubles(lastCovariance, 0, lastCovariance.length);
    }
    out.writeVarLong(lastStep, true);
    out.writeVarLong(answeredThrough + 1, true);
    kryo.writeObjectOrNull(out, laser, LaserParams.class);
    return out.toBytes();
  }

  /** The gate's scan of the last stillness: at most a laser's beams. */
  private static float[] readRanges(Input in) {
    if (!in.readBoolean()) {
      return null;
    }
    int n = in.readVarInt(true);
    if (n > LaserParams.MAX_BEAMS) {
      throw new IllegalArgumentException("a dispatcher snapshot with a scan of " + n + " beams");
    }
    return in.readFloats(n);
  }

  static DispatchSnapshot decode(Kryo kryo, byte[] bytes, SlamConfig config) {
    Input in = new Input(bytes);
    int kept = in.readVarInt(true);
    if (kept > OdometryPairing.MAX_KEPT) {
      throw new IllegalArgumentException("a dispatcher snapshot with " + kept
          + " odometry poses kept (at most " + OdometryPairing.MAX_KEPT + ")");
    }
    List<StampedPose> track = new ArrayList<>(kept);
    for (int k = 0; k < kept; k++) {
      track.add(new StampedPose(in.readDouble(), kryo.readObject(in, Pose2D.class)));
    }
    OdometryPairing pairing = OdometryPairing.restore(config, track);
    UpdateGate gate = UpdateGate.restore(config, new UpdateGate.State(
        kryo.readObjectOrNull(in, Pose2D.class), in.readDouble(), in.readDouble(),
        in.readDouble(), in.readBoolean(), in.readDouble(), in.readDouble(), in.readDouble(),
        kryo.readObject(in, Pose2D.class), in.readDouble(), readRanges(in),
        in.readVarInt(true), in.readDouble(), in.readDouble(), in.readDouble(),
        in.readDouble()));
    int nextReadingIndex = in.readVarInt(true);
    long step = in.readVarLong(true);
    Pose2D previousOdometry = kryo.readObjectOrNull(in, Pose2D.class);
    Pose2D lastBest = kryo.readObjectOrNull(in, Pose2D.class);
    Pose2D lastBestOdometry = kryo.readObjectOrNull(in, Pose2D.class);
    double[] covariance = in.readBoolean() ? in.readDoubles(in.readVarInt(true)) : null;
    long lastStep = in.readVarLong(true);
    long answeredThrough = in.readVarLong(true) - 1;
    LaserParams laser = kryo.readObjectOrNull(in, LaserParams.class);
    return new DispatchSnapshot(pairing, gate, nextReadingIndex, step, previousOdometry, lastBest,
        lastBestOdometry, covariance, lastStep, answeredThrough, laser);
  }
}
