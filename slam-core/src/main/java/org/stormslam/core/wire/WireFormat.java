package org.stormslam.core.wire;

import org.stormslam.core.sensor.LaserParams;

/**
 * Constants and bounds of the stormslam wire format (docs/wire-format.md). Version 2 changed the
 * map reply (a whole map or the changes since an acknowledged one) and added the map
 * acknowledgement and the scan refusal; the other messages kept their version-1 layout and are still written as
 * version 1, so a version-1 reader reads them.
 */
public final class WireFormat {

  /** "SSLM" as the first four bytes of every frame. */
  public static final byte[] MAGIC = {'S', 'S', 'L', 'M'};

  /** The newest version this codec reads and writes. */
  public static final int VERSION = 2;
  /** The first version: scans, pose and trajectory replies are still written with it. */
  public static final int VERSION_1 = 1;
  public static final int TYPE_SCAN = 1;
  public static final int TYPE_POSE_REPLY = 2;
  public static final int TYPE_MAP_REPLY = 3;
  public static final int TYPE_TRAJECTORY_REPLY = 4;
  /** Version 2: gateway to cloud, the map the gateway now holds (or a request for a whole one). */
  public static final int TYPE_MAP_ACK = 5;
  /** Version 2: cloud to gateway, a scan that breaks a per-session limit is not taken. */
  public static final int TYPE_SCAN_REFUSAL = 6;
  /** Version 2: a trajectory reply (type 4's layout) built when the session went quiet. */
  public static final int TYPE_SETTLED_TRAJECTORY_REPLY = 7;
  /** Version-2 map reply forms. */
  public static final int MAP_WHOLE = 0;
  public static final int MAP_CHANGES = 1;
  /** A patch side is a u16. */
  public static final int MAX_PATCH_SIDE = 0xFFFF;
  public static final int HEADER_SIZE = 12;

  public static final int MAX_BEAMS = LaserParams.MAX_BEAMS;
  public static final int MAX_CELLS = 64 * 1024 * 1024;
  public static final int MAX_TRAJECTORY_POSES = 2 * 1024 * 1024;
  /** Bytes of one trajectory entry: u64 sequence and f64 x, y, theta. */
  public static final int TRAJECTORY_POSE_BYTES = 32;
  public static final int MAX_SESSION_BYTES = 64;
  public static final int MAX_TIMINGS = 64;
  public static final int MAX_TIMING_NAME_BYTES = 64;
  /** A string's length is a u8. */
  public static final int MAX_REFUSAL_DETAIL_BYTES = 255;
  public static final int MAX_FRAME_BYTES = 80 * 1024 * 1024;

  private WireFormat() {}
}
