<?xml version="1.0" encoding="UTF-8"?>
<!-- Logging of the local runner and the tests: stormslam's own messages, warnings from the
     rest (Storm, ZooKeeper and Qpid are chatty at INFO). -->
<Configuration status="WARN">
  <Appenders>
    <Console name="err" target="SYSTEM_ERR">
      <PatternLayout pattern="%d{HH:mm:ss.SSS} %-5level %c{1} - %msg%n"/>
    </Console>
  </Appenders>
  <Loggers>
    <Logger name="org.stormslam" level="INFO"/>
    <Root level="WARN"><AppenderRef ref="err"/></Root>
  </Loggers>
</Configuration>
