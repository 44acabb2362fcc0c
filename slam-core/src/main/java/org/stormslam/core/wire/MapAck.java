package org.stormslam.core.wire;

/**
 * Gateway to cloud (version 2): the gateway now holds the map of {@code step}, so the cloud may
 * send the next one as the changes since it; or, with {@code wholeRequested}, the gateway could
 * not assemble a map (a gap) and asks for the newest map whole ({@code step} is then the step of
 * the reply it could not use).
 */
public record MapAck(String session, long step, boolean wholeRequested) implements WireMessage {

  public MapAck {
    WireMessage.checkName("session", session, WireFormat.MAX_SESSION_BYTES);
    WireMessage.checkCounter("step", step);
  }
}
