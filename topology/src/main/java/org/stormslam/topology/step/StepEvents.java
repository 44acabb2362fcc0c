package org.stormslam.topology.step;

/**
 * Where the step protocol counts what happened (stale and duplicate messages, timeouts,
 * substitutions, lost tasks): the bolts pass their Storm metrics, tests a plain counter.
 */
@FunctionalInterface
public interface StepEvents {

  void count(String event);

  StepEvents NONE = event -> {};
}
