<?xml version="1.0" encoding="UTF-8"?>
<!-- The classpaths of a Storm installation, for tools/cluster.sh: profile "daemons" resolves
     storm-server (Nimbus, Supervisor: storm.home/lib), profile "worker" storm-client (workers and
     clients: storm.home/lib-worker), each with Storm's own dependency versions. Not a module of
     the build; tools/cluster.sh passes -Dstorm.version from the parent POM. -->
<project xmlns="http://maven.apache.org/POM/4.0.0"
         xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://maven.apache.org/POM/4.0.0 http://maven.apache.org/xsd/maven-4.0.0.xsd">
  <modelVersion>4.0.0</modelVersion>
  <groupId>org.stormslam</groupId>
  <artifactId>storm-home</artifactId>
  <version>0.1.0-SNAPSHOT</version>
  <packaging>pom</packaging>

  <properties>
    <storm.version>2.8.3</storm.version>
    <project.build.sourceEncoding>UTF-8</project.build.sourceEncoding>
  </properties>

  <profiles>
    <profile>
      <id>daemons</id>
      <dependencies>
        <dependency>
          <groupId>org.apache.storm</groupId>
          <artifactId>storm-server</artifactId>
          <version>${storm.version}</version>
        </dependency>
      </dependencies>
    </profile>
    <profile>
      <id>worker</id>
      <dependencies>
        <dependency>
          <groupId>org.apache.storm</groupId>
          <artifactId>storm-client</artifactId>
          <version>${storm.version}</version>
        </dependency>
      </dependencies>
    </profile>
  </profiles>

  <build>
    <plugins>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-dependency-plugin</artifactId>
        <version>3.8.1</version>
      </plugin>
    </plugins>
  </build>
</project>
