package org.stormslam.topology.checkpoint;

/** The JVM's store (local mode) keeps the contract. */
class InMemoryCheckpointStoreTest extends CheckpointStoreContract {

  @Override
  CheckpointStore store() {
    return InMemoryCheckpointStore.JVM;
  }
}
