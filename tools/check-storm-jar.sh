#!/usr/bin/env bash
# Verifies the shaded topology jar (topology/target/topology-*-storm.jar, docs/cluster.md):
# what must be inside, what must not, and that com.rabbitmq, Jackson, SnakeYAML and Jedis (with
# its pool) are relocated in the entries and in the bytecode of our classes that use them. Exits
# 1 naming every problem.
#   tools/check-storm-jar.sh [JAR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
JAR="${1:-$(ls "$ROOT"/topology/target/topology-*-storm.jar 2>/dev/null | head -1)}"
[[ -n "$JAR" && -f "$JAR" ]] || { echo "check-storm-jar: no shaded jar (build the topology module first)" >&2; exit 1; }
command -v unzip >/dev/null || { echo "check-storm-jar: needs unzip" >&2; exit 1; }

SHADED=org/stormslam/shaded
entries="$(unzip -Z1 "$JAR")"
problems=()

# classes a worker needs from us; one representative entry per artifact
must_have=(
  org/stormslam/topology/SlamTopology.class
  org/stormslam/core/filter/SlamProcessor.class
  org/ejml/data/DMatrixRMaj.class
  "$SHADED/org/yaml/snakeyaml/Yaml.class"
  "$SHADED/com/rabbitmq/client/ConnectionFactory.class"
  "$SHADED/com/fasterxml/jackson/databind/ObjectMapper.class"
  "$SHADED/com/fasterxml/jackson/core/JsonFactory.class"
  org/apache/curator/framework/CuratorFramework.class
  org/apache/curator/framework/recipes/cache/CuratorCache.class
  org/apache/curator/RetryPolicy.class
  org/apache/zookeeper/ZooKeeper.class
  org/apache/zookeeper/ClientCnxnSocketNIO.class
  org/apache/jute/Record.class
  io/netty/handler/ssl/SslContext.class
  "$SHADED/redis/clients/jedis/RedisClient.class"
  "$SHADED/org/apache/commons/pool2/impl/GenericObjectPool.class"
)
for e in "${must_have[@]}"; do
  grep -qxF "$e" <<<"$entries" || problems+=("missing $e")
done

# what the worker provides (Storm, Kryo, logging), what is for the local runner or tests only,
# and the unrelocated copies of what we relocate
must_not_prefix=(
  org/apache/storm/ com/esotericsoftware/ org/objenesis/
  com/rabbitmq/ com/fasterxml/ org/yaml/ META-INF/versions/
  redis/ org/apache/commons/pool2/ org/json/ com/google/gson/
  org/apache/qpid/ tools/jackson/ org/bouncycastle/ com/github/benmanes/
  org/apache/curator/test/ org/junit/ org/opentest4j/ org/apiguardian/
  org/slf4j/ org/apache/logging/ org/apache/log4j/ ch/qos/
  org/stormslam/cli/ picocli/ me/tongfei/ org/jline/
  com/google/common/ io/netty/internal/tcnative/ io/netty/channel/epoll/ org/xerial/
)
for p in "${must_not_prefix[@]}"; do
  n="$(grep -c "^${p//./\\.}" <<<"$entries" || true)"
  [[ "$n" == 0 ]] || problems+=("$n entries under $p")
done
for f in defaults.yaml storm.yaml log4j2.xml logback.xml; do
  grep -qxF "$f" <<<"$entries" && problems+=("carries $f (would shadow the cluster's)")
done

# bytecode: the constant pools of our classes name the relocated packages only
command -v javap >/dev/null || { echo "check-storm-jar: needs javap (a JDK)" >&2; exit 1; }
mapfile -t ours < <(grep -E '^org/stormslam/(topology|core)/.*\.class$' <<<"$entries" |
  sed 's/\.class$//; s#/#.#g')
pool="$(javap -v -cp "$JAR" "${ours[@]}" 2>&1)" || { problems+=("javap failed: ${pool:0:300}"); pool=""; }
for pkg in com/rabbitmq com/fasterxml/jackson org/yaml/snakeyaml redis/clients org/apache/commons/pool2; do
  # a reference is the package name not preceded by the shaded prefix (or any other path)
  n="$(grep -cE "(^|[^/A-Za-z0-9_\$])L?${pkg}/" <<<"$pool" || true)"
  [[ "$n" == 0 ]] || problems+=("$n unrelocated references to $pkg in our classes")
done
for pkg in com/rabbitmq/client redis/clients/jedis; do
  grep -qF "$SHADED/$pkg/" <<<"$pool" ||
    problems+=("none of our classes refers to $SHADED/$pkg (relocation did not apply?)")
done

if ((${#problems[@]})); then
  echo "check-storm-jar: FAIL $JAR" >&2
  printf '  %s\n' "${problems[@]}" >&2
  exit 1
fi
echo "check-storm-jar: OK $(basename "$JAR") ($(grep -c . <<<"$entries") entries, $(du -h "$JAR" | cut -f1))"
