package org.stormslam.topology.messages;

import java.util.List;

/**
 * A ScanMatcher task's part of a checkpoint: the values of its particles (with their trajectory
 * heads) and, per particle, the ids of its map's patches (the patches themselves are in the
 * store once each, by id).
 */
public record TaskCheckpoint(ParticleValuesMessage values, List<MapTransferMessage> maps) {

  public TaskCheckpoint {
    if (values.values().size() != maps.size()) {
      throw new IllegalArgumentException(values.values().size() + " particles but "
          + maps.size() + " maps");
    }
    maps = List.copyOf(maps);
  }
}
