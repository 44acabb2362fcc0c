package org.stormslam.topology.checkpoint;

/**
 * A checkpoint store could not do what was asked (unreachable, timed out, refused), or a
 * checkpoint cannot be completed (a part is missing). The message names the store by host and
 * port, never by its credentials. Callers carry on without the checkpoint.
 */
public final class CheckpointException extends RuntimeException {

  public CheckpointException(String message) {
    super(message);
  }

  public CheckpointException(String message, Throwable cause) {
    super(message, cause);
  }
}
