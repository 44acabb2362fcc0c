package org.stormslam.topology.messages;

import java.util.List;
import org.stormslam.core.map.PatchedGrid.PlacedPatch;

/**
 * Source task → destination task: the map of relocated particle {@code particleIndex}. Only the
 * patches the destination lacks travel; {@code allPatchIds} lists every patch of the map (in
 * {@link org.stormslam.core.map.PatchedGrid#export()} order) so the destination rebuilds it from
 * these plus the ones it already holds.
 */
public record MapTransferMessage(
    String session,
    long step,
    int destinationTask,
    int particleIndex,
    List<PlacedPatch> patchesNotAlreadyThere,
    long[] allPatchIds) {

  public MapTransferMessage {
    MessageChecks.session(session);
    MessageChecks.step(step);
    MessageChecks.nonNegative(destinationTask, "destination task");
    MessageChecks.nonNegative(particleIndex, "particle index");
    patchesNotAlreadyThere = List.copyOf(patchesNotAlreadyThere);
    allPatchIds = allPatchIds.clone();
  }

  @Override
  public long[] allPatchIds() {
    return allPatchIds.clone();
  }
}
