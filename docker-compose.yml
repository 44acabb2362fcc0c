# stormslam on a Storm 2.8.3 cluster in containers (README: "Deploying with Docker Compose").
#
#   cp .env.example .env && $EDITOR .env        # credentials: .env is never committed
#   mvn -B -DskipTests package         # the shaded jar the submit service uploads, and its client jar
#   docker-compose up -d --scale supervisor=3   # ZooKeeper, RabbitMQ, Redis, Nimbus, 3 supervisors, UI
#   docker-compose run --rm submit              # submit the topology (one shot)
#   docker-compose run --rm gateway replay /data/aces_300.clf --zk zookeeper:2181 --out /out/run
#
# Images are public and pinned: storm matches <storm.version> of pom.xml (2.8.3), zookeeper the
# 3.9 line Storm 2.8.3 ships, redis the 7.0 line Debian ships (tools/ci-services.sh). Published
# ports bind to 127.0.0.1 only (the UI, the broker for a gateway on this machine); Nimbus, the
# supervisors, their worker slots and Redis stay on the compose network. tools/check-compose.sh validates this file and checks it against the scripts.

# every storm command names ZooKeeper and Nimbus by their service names
x-storm: &storm
  image: storm:2.8.3
  restart: unless-stopped
  depends_on: [zookeeper]

# for those that talk to the broker: the supervisors (their workers read it, docs/cluster.md),
# the submit service (SubmitTopology checks it) and the gateway
x-broker: &broker
  STORMSLAM_BROKER_URL: amqp://${RABBITMQ_USER:?set RABBITMQ_USER in .env}:${RABBITMQ_PASSWORD:?set RABBITMQ_PASSWORD in .env}@rabbitmq:5672/%2F

# the gateway registry's digest ACL (README "The ZooKeeper registry"): the gateways register
# with these credentials, the workers' LaserScanSpouts read the protected records with them
x-registry: &registry
  STORMSLAM_ZK_DIGEST: ${ZK_REGISTRY_USER:?set ZK_REGISTRY_USER in .env}:${ZK_REGISTRY_PASSWORD:?set ZK_REGISTRY_PASSWORD in .env}

# the checkpoint store (map --cluster's and SubmitTopology's default): each worker reads its URL
x-redis: &redis
  STORMSLAM_REDIS_URL: redis://:${REDIS_PASSWORD:?set REDIS_PASSWORD in .env}@redis:6379/0

services:
  zookeeper:
    image: zookeeper:3.9.4
    restart: unless-stopped
    environment:
      ZOO_4LW_COMMANDS_WHITELIST: srvr

  rabbitmq:
    image: rabbitmq:3.13.7
    restart: unless-stopped
    environment:
      RABBITMQ_DEFAULT_USER: ${RABBITMQ_USER:?set RABBITMQ_USER in .env}
      RABBITMQ_DEFAULT_PASS: ${RABBITMQ_PASSWORD:?set RABBITMQ_PASSWORD in .env}
    ports:
      - "127.0.0.1:5672:5672"

  redis:
    image: redis:7.0.15
    restart: unless-stopped
    # checkpoints live as long as a run: nothing on disk; a password, as the network is shared
    command: >-
      sh -c 'exec redis-server --save "" --appendonly no --requirepass "$$REDIS_PASSWORD"'
    environment:
      REDIS_PASSWORD: ${REDIS_PASSWORD:?set REDIS_PASSWORD in .env}

  nimbus:
    <<: *storm
    # every Storm daemon advertises its container's address, as tools/cluster.sh's hosts do
    command: >-
      sh -c 'exec storm nimbus -c "storm.zookeeper.servers=[zookeeper]" -c "nimbus.seeds=[nimbus]"
      -c storm.local.hostname="$$(hostname -i)" -c nimbus.thrift.port=6627'

  supervisor:
    <<: *storm
    depends_on: [zookeeper, nimbus, rabbitmq, redis]
    environment:
      <<: [*broker, *redis, *registry]
    command: >-
      sh -c 'exec storm supervisor -c "storm.zookeeper.servers=[zookeeper]" -c "nimbus.seeds=[nimbus]" -c storm.local.hostname="$$(hostname -i)"
      -c supervisor.thrift.port=6628 -c "supervisor.slots.ports=[6700, 6701]"'

  ui:
    <<: *storm
    depends_on: [nimbus]
    command: sh -c 'exec storm ui -c "storm.zookeeper.servers=[zookeeper]" -c "nimbus.seeds=[nimbus]" -c ui.port=8080'
    ports:
      - "127.0.0.1:8080:8080"

  # one shot: uploads the shaded jar built on the host and submits the topology; the command line
  # (SubmitTopology, picocli) comes from the client jar on this process's classpath only
  # (STORM_EXT_CLASSPATH), never into the jar the workers load
  submit:
    <<: *storm
    restart: "no"
    depends_on: [nimbus, supervisor]
    profiles: [submit]
    environment:
      <<: *broker
      STORM_EXT_CLASSPATH: /cli/cli-0.1.0-SNAPSHOT-submit.jar
    volumes:
      - ./topology/target:/jars:ro
      - ./cli/target:/cli:ro
      - ./config:/config:ro
    command: >-
      sh -c 'exec storm jar -c "storm.zookeeper.servers=[zookeeper]" -c "nimbus.seeds=[nimbus]" /jars/topology-0.1.0-SNAPSHOT-storm.jar
      org.stormslam.cli.cluster.SubmitTopology --name stormslam
      --config /config/${STORMSLAM_CONFIG:-ros-defaults.yaml}
      --parallelism ${STORMSLAM_PARALLELISM:-2} --workers ${STORMSLAM_WORKERS:-2}
      --zk zookeeper:2181'

  gateway:
    build:
      context: .
      dockerfile: gateway/Dockerfile
    image: stormslam-gateway:0.1.0
    profiles: [gateway]
    depends_on: [rabbitmq, zookeeper]
    environment:
      <<: [*broker, *registry]
    volumes:
      - ./data:/data:ro
      - ./out/compose:/out
