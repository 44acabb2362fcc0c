package org.stormslam.core.wire;

import org.stormslam.core.sensor.LaserReading;

/** A scan message: one reading of a session, with its sequence number (0, 1, 2, ...). */
public record ScanFrame(String session, long sequence, LaserReading reading)
    implements WireMessage {

  public ScanFrame {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("sequence", sequence);
    if (reading == null) {
      throw new IllegalArgumentException("no reading");
    }
  }
}
