package org.stormslam.core.filter;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertFalse;
import static org.junit.jupiter.api.Assertions.assertTrue;
import static org.junit.jupiter.api.Assertions.assertNotSame;
import static org.junit.jupiter.api.Assertions.assertSame;

import org.junit.jupiter.api.Test;
import org.stormslam.core.geometry.Pose2D;
import org.stormslam.core.map.Patch;
import org.stormslam.core.map.PatchIds;
import org.stormslam.core.map.PatchedGrid;

/** Resampled descendants ({@link Particle#descendant}, {@link SlamProcessor#descendants}). */
class ParticleTest {

  private static Particle particle(double x, double logWeight, double weightSum) {
    PatchedGrid g = new PatchedGrid(0.5, -5, -5, 5, 5);
    g.addHit(1, 1, 0.75, 0.75, new PatchIds(0));
    TrajectoryNode node = new TrajectoryNode(null, 0, 0, new Pose2D(x, 0, 0));
    return new Particle(new Pose2D(x, 0, 0), logWeight, weightSum, g, node);
  }

  @Test
  void aDescendantKeepsPoseNodeAndWeightSumAndResetsTheLogWeight() {
    Particle p = particle(1, -3, -10);
    Particle d = p.descendant(false);
    assertEquals(p.pose(), d.pose());
    assertSame(p.node(), d.node());
    assertEquals(-10, d.weightSum());
    assertEquals(0, d.logWeight());
  }

  @Test
  void descendantsShareMapsCopyOnWriteUnlessTheyAreTheOnlyCopy() {
    Particle a = particle(1, -1, -1);
    Particle b = particle(2, -2, -2);
    Particle c = particle(3, -3, -3);
    PatchedGrid aGrid = a.grid();
    Particle[] next = SlamProcessor.descendants(new Particle[] {a, b, c}, new int[] {0, 0, 2});
    assertEquals(a.pose(), next[0].pose());
    assertEquals(a.pose(), next[1].pose());
    assertEquals(c.pose(), next[2].pose());
    assertSame(c.grid(), next[2].grid(), "the only copy takes the map over");
    assertNotSame(next[0].grid(), next[1].grid());
    Patch shared = aGrid.patchAt(1, 1);
    assertSame(shared, next[0].grid().patchAt(1, 1));
    assertSame(shared, next[1].grid().patchAt(1, 1));
    next[0].grid().addHit(2, 2, 1.25, 1.25, new PatchIds(1));
    assertTrue(next[0].grid().occupied(2, 2));
    assertFalse(next[1].grid().occupied(2, 2), "copy-on-write between siblings");
    assertEquals(0, shared.visits(Patch.cellIndex(2, 2)));
  }
}
