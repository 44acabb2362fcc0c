package org.stormslam.topology.messages;

/** A message of one session's step protocol: a bolt serving several sessions routes it by id. */
public interface SessionMessage {

  String session();
}
