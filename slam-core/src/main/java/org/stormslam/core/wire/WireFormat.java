package org.stormslam.core.wire;

import org.stormslam.core.sensor.LaserParams;

/** Constants and bounds of the stormslam wire format, version 1 (docs/wire-format.md). */
public final class WireFormat {

  /** "SSLM" as the first four bytes of every frame. */
  public static final byte[] MAGIC = {'S', 'S', 'L', 'M'};

  public static final int VERSION = 1;
  public static final int TYPE_SCAN = 1;
  public static final int TYPE_POSE_REPLY = 2;
  public static final int TYPE_MAP_REPLY = 3;
  public static final int TYPE_TRAJECTORY_REPLY = 4;
  public static final int HEADER_SIZE = 12;

  public static final int MAX_BEAMS = LaserParams.MAX_BEAMS;
  public static final int MAX_CELLS = 64 * 1024 * 1024;
  public static final int MAX_TRAJECTORY_POSES = 2 * 1024 * 1024;
  /** Bytes of one trajectory entry: u64 sequence and f64 x, y, theta. */
  public static final int TRAJECTORY_POSE_BYTES = 32;
  public static final int MAX_SESSION_BYTES = 64;
  public static final int MAX_TIMINGS = 64;
  public static final int MAX_TIMING_NAME_BYTES = 64;
  public static final int MAX_FRAME_BYTES = 80 * 1024 * 1024;

  private WireFormat() {}
}
