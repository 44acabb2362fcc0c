package org.stormslam.topology.local;

/** {@link DistributedEqualsSerial} on the embedded broker (Qpid Broker-J), the default. */
class QpidDistributedEqualsSerialTest extends DistributedEqualsSerial {

  @Override
  String brokerUrl() {
    return null;
  }

  @Override
  String brokerName() {
    return "qpid";
  }
}
