package org.stormslam.topology.assign;

import java.util.Arrays;

/**
 * A particle's map as the assigner sees it: the ids of its patches and the size in bytes that
 * each would take on the wire. Arrays are copied in and never exposed.
 */
public final class MapFootprint {

  private final long[] patchIds;
  private final int[] patchBytes;

  public MapFootprint(long[] patchIds, int[] patchBytes) {
    if (patchIds.length != patchBytes.length) {
      throw new IllegalArgumentException(
          patchIds.length + " patch ids but " + patchBytes.length + " sizes");
    }
    for (int b : patchBytes) {
      if (b < 0) {
        throw new IllegalArgumentException("negative patch size: " + b);
      }
    }
    this.patchIds = patchIds.clone();
    this.patchBytes = patchBytes.clone();
  }

  /** Bytes of the patches whose ids are not in {@code heldSorted} (ascending ids). */
  long bytesMissingFrom(long[] heldSorted) {
    long sum = 0;
    for (int k = 0; k < patchIds.length; k++) {
      if (Arrays.binarySearch(heldSorted, patchIds[k]) < 0) {
        sum += patchBytes[k];
      }
    }
    return sum;
  }
}
