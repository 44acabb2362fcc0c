package org.stormslam.topology.broker;

/** The broker could not be reached, refused an operation, or did not answer in time. */
public final class TransportException extends Exception {

  public TransportException(String message, Throwable cause) {
    super(message, cause);
  }

  public TransportException(String message) {
    super(message);
  }
}
