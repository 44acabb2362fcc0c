<?xml version="1.0" encoding="UTF-8"?>
<project xmlns="http://maven.apache.org/POM/4.0.0"
         xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://maven.apache.org/POM/4.0.0 http://maven.apache.org/xsd/maven-4.0.0.xsd">
  <modelVersion>4.0.0</modelVersion>
  <parent>
    <groupId>org.stormslam</groupId>
    <artifactId>stormslam-parent</artifactId>
    <version>0.1.0-SNAPSHOT</version>
  </parent>

  <artifactId>topology</artifactId>
  <name>topology</name>
  <description>The Storm topology's foundations: particle reassignment, Kryo serializers, the AMQP transport and the embedded broker</description>

  <dependencies>
    <dependency>
      <groupId>org.stormslam</groupId>
      <artifactId>slam-core</artifactId>
    </dependency>
    <dependency>
      <!-- provided by storm-client on a worker's classpath -->
      <groupId>com.esotericsoftware</groupId>
      <artifactId>kryo</artifactId>
      <scope>provided</scope>
    </dependency>
    <dependency>
      <groupId>com.rabbitmq</groupId>
      <artifactId>amqp-client</artifactId>
    </dependency>
    <dependency>
      <!-- the embedded broker of the local runner -->
      <groupId>org.apache.qpid</groupId>
      <artifactId>qpid-broker-core</artifactId>
    </dependency>
    <dependency>
      <groupId>org.apache.qpid</groupId>
      <artifactId>qpid-broker-plugins-amqp-0-8-protocol</artifactId>
    </dependency>
    <dependency>
      <groupId>org.apache.qpid</groupId>
      <artifactId>qpid-broker-plugins-memory-store</artifactId>
    </dependency>
    <dependency>
      <!-- on every worker's classpath; the shaded jar must not carry it -->
      <groupId>org.apache.storm</groupId>
      <artifactId>storm-client</artifactId>
      <scope>provided</scope>
    </dependency>
    <dependency>
      <!-- LocalCluster, for the local runner and the tests; never in the shaded jar -->
      <groupId>org.apache.storm</groupId>
      <artifactId>storm-server</artifactId>
      <scope>provided</scope>
    </dependency>
    <dependency>
      <!-- gateway records in ZooKeeper are JSON. Storm's worker classpath (lib-worker: storm-client
           and its dependencies) has no unshaded Jackson, only storm-server's lib/ has: the
           shaded jar carries it, relocated -->
      <groupId>com.fasterxml.jackson.core</groupId>
      <artifactId>jackson-databind</artifactId>
    </dependency>
    <dependency>
      <!-- the checkpoint store that outlives a worker (RedisCheckpointStore) -->
      <groupId>redis.clients</groupId>
      <artifactId>jedis</artifactId>
    </dependency>
    <dependency>
      <groupId>org.apache.curator</groupId>
      <artifactId>curator-framework</artifactId>
    </dependency>
    <dependency>
      <groupId>org.apache.curator</groupId>
      <artifactId>curator-recipes</artifactId>
    </dependency>
    <dependency>
      <!-- TestingServer: the embedded ZooKeeper of the local runner -->
      <groupId>org.apache.curator</groupId>
      <artifactId>curator-test</artifactId>
    </dependency>
    <dependency>
      <groupId>org.stormslam</groupId>
      <artifactId>slam-core</artifactId>
      <version>${project.version}</version>
      <type>test-jar</type>
      <scope>test</scope>
    </dependency>
    <dependency>
      <groupId>org.junit.jupiter</groupId>
      <artifactId>junit-jupiter</artifactId>
      <scope>test</scope>
    </dependency>
    <dependency>
      <groupId>com.code-intelligence</groupId>
      <artifactId>jazzer-junit</artifactId>
      <scope>test</scope>
    </dependency>
    <dependency>
      <groupId>org.openjdk.jmh</groupId>
      <artifactId>jmh-core</artifactId>
      <scope>test</scope>
    </dependency>
    <dependency>
      <groupId>org.openjdk.jmh</groupId>
      <artifactId>jmh-generator-annprocess</artifactId>
      <scope>test</scope>
    </dependency>
  </dependencies>

  <build>
    <plugins>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-surefire-plugin</artifactId>
        <configuration>
          <systemPropertyVariables>
            <log4j2.configurationFile>${project.basedir}/config/log4j2-local.xml</log4j2.configurationFile>
          </systemPropertyVariables>
        </configuration>
      </plugin>
      <plugin>
        <!-- JMH benchmarks live in their own source set, compiled with the tests -->
        <groupId>org.codehaus.mojo</groupId>
        <artifactId>build-helper-maven-plugin</artifactId>
        <executions>
          <execution>
            <id>jmh-sources</id>
            <phase>generate-test-sources</phase>
            <goals><goal>add-test-source</goal></goals>
            <configuration>
              <sources><source>src/jmh/java</source></sources>
            </configuration>
          </execution>
        </executions>
      </plugin>
      <plugin>
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-dependency-plugin</artifactId>
        <executions>
          <execution>
            <id>bench-classpath</id>
            <phase>package</phase>
            <goals><goal>build-classpath</goal></goals>
            <configuration>
              <outputFile>${project.build.directory}/bench-classpath.txt</outputFile>
              <includeScope>test</includeScope>
            </configuration>
          </execution>
        </executions>
      </plugin>
      <plugin>
        <!-- topology-VERSION-storm.jar, the jar uploaded to Storm (docs/cluster.md): our classes and
             what a worker lacks; never Storm, Kryo, logging bindings, the embedded broker or
             the embedded ZooKeeper. tools/check-storm-jar.sh verifies the contents. -->
        <groupId>org.apache.maven.plugins</groupId>
        <artifactId>maven-shade-plugin</artifactId>
        <executions>
          <execution>
            <id>storm-jar</id>
            <phase>package</phase>
            <goals><goal>shade</goal></goals>
            <configuration>
              <shadedArtifactAttached>true</shadedArtifactAttached>
              <shadedClassifierName>storm</shadedClassifierName>
              <createDependencyReducedPom>false</createDependencyReducedPom>
              <artifactSet>
                <!-- a list of what goes in, so that a new dependency stays out until added -->
                <includes>
                  <include>org.stormslam:*</include>
                  <include>org.yaml:snakeyaml</include>
                  <include>org.ejml:*</include>
                  <include>com.rabbitmq:amqp-client</include>
                  <include>com.fasterxml.jackson.core:*</include>
                  <include>org.apache.curator:curator-framework</include>
                  <include>org.apache.curator:curator-client</include>
                  <include>org.apache.curator:curator-recipes</include>
                  <!-- Storm's own ZooKeeper client is relocated (org.apache.storm.shade.…):
                       Curator needs the plain one -->
                  <include>org.apache.zookeeper:zookeeper</include>
                  <include>org.apache.zookeeper:zookeeper-jute</include>
                  <!-- the ZooKeeper client's configuration loads X509Util, which needs Netty's
                       SslContext even without TLS (Storm's Netty is relocated); the native
                       transports and tcnative stay out -->
                  <include>io.netty:netty-handler</include>
                  <include>io.netty:netty-common</include>
                  <include>io.netty:netty-resolver</include>
                  <include>io.netty:netty-buffer</include>
                  <include>io.netty:netty-transport</include>
                  <include>io.netty:netty-codec</include>
                  <include>io.netty:netty-transport-native-unix-common</include>
                  <!-- the Redis checkpoint store: Jedis and what it loads -->
                  <include>redis.clients:jedis</include>
                  <include>redis.clients.authentication:redis-authx-core</include>
                  <include>org.apache.commons:commons-pool2</include>
                  <include>org.json:json</include>
                  <include>com.google.code.gson:gson</include>
                </includes>
              </artifactSet>
              <relocations>
                <relocation>
                  <!-- the worker's classpath has amqp-client 5.26 (storm-client → metrics-graphite)
                       ahead of the topology jar -->
                  <pattern>com.rabbitmq</pattern>
                  <shadedPattern>org.stormslam.shaded.com.rabbitmq</shadedPattern>
                </relocation>
                <relocation>
                  <!-- never meet the Jackson of Storm's lib/ or of a cluster's extlib/ -->
                  <pattern>com.fasterxml.jackson</pattern>
                  <shadedPattern>org.stormslam.shaded.com.fasterxml.jackson</shadedPattern>
                </relocation>
                <relocation>
                  <!-- a cluster client (`storm jar`, or SubmitTopology on Storm's classpath) may
                       put Storm's lib/ first, which has SnakeYAML 2.2 (storm-server); slam-core
                       reads the config with its own -->
                  <pattern>org.yaml.snakeyaml</pattern>
                  <shadedPattern>org.stormslam.shaded.org.yaml.snakeyaml</shadedPattern>
                </relocation>
                <relocation>
                  <!-- Jedis and its pool, JSON and Gson: never meet a cluster's extlib/ copies -->
                  <pattern>redis.clients</pattern>
                  <shadedPattern>org.stormslam.shaded.redis.clients</shadedPattern>
                </relocation>
                <relocation>
                  <pattern>org.apache.commons.pool2</pattern>
                  <shadedPattern>org.stormslam.shaded.org.apache.commons.pool2</shadedPattern>
                </relocation>
                <relocation>
                  <pattern>org.json</pattern>
                  <shadedPattern>org.stormslam.shaded.org.json</shadedPattern>
                </relocation>
                <relocation>
                  <pattern>com.google.gson</pattern>
                  <shadedPattern>org.stormslam.shaded.com.google.gson</shadedPattern>
                </relocation>
              </relocations>
              <filters>
                <filter>
                  <!-- the shade plugin does not relocate multi-release entries: keep the base
                       classes only (the versioned ones are speed-ups) -->
                  <artifact>org.yaml:snakeyaml</artifact>
                  <excludes><exclude>META-INF/versions/**</exclude></excludes>
                </filter>
                <filter>
                  <artifact>com.fasterxml.jackson.core:*</artifact>
                  <excludes><exclude>META-INF/versions/**</exclude></excludes>
                </filter>
                <filter>
                  <artifact>*:*</artifact>
                  <excludes>
                    <exclude>module-info.class</exclude>
                    <exclude>META-INF/versions/*/module-info.class</exclude>
                    <exclude>META-INF/*.SF</exclude>
                    <exclude>META-INF/*.DSA</exclude>
                    <exclude>META-INF/*.RSA</exclude>
                    <exclude>META-INF/DEPENDENCIES</exclude>
                    <exclude>log4j2*.xml</exclude>
                    <exclude>logback*.xml</exclude>
                  </excludes>
                </filter>
              </filters>
              <transformers>
                <transformer implementation="org.apache.maven.plugins.shade.resource.ServicesResourceTransformer"/>
                <transformer implementation="org.apache.maven.plugins.shade.resource.ApacheLicenseResourceTransformer"/>
                <transformer implementation="org.apache.maven.plugins.shade.resource.ApacheNoticeResourceTransformer"/>
              </transformers>
            </configuration>
          </execution>
        </executions>
      </plugin>
    </plugins>
  </build>
</project>
