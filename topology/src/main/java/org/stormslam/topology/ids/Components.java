package org.stormslam.topology.ids;

/** The topology's component ids (the paper's component names). */
public final class Components {

  public static final String SPOUT = "LaserScanSpout";
  public static final String DISPATCHER = "DispatcherBolt";
  public static final String SCAN_MATCHER = "ScanMatcherBolt";
  public static final String RESAMPLER = "ResamplingBolt";
  public static final String MAP_BUILDER = "MapBuildingBolt";
  public static final String BEST_PARTICLE_SEND = "BestParticleSendBolt";
  public static final String MAP_SEND = "MapSendBolt";

  private Components() {}
}
