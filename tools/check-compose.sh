#!/usr/bin/env bash
# Validates docker-compose.yml without a Docker engine (Debian's docker-compose 1.29 parses,
# interpolates and checks it: `config -q`) and checks that it agrees with the rest of the
# repository: the Storm image is pom.xml's <storm.version>, the jar the submit service uploads is
# the one Maven builds, the Storm ports are tools/cluster.sh's defaults, the broker URL's
# variable is the one SubmitTopology and the gateway read, so is the registry credentials' (for
# the supervisors and the gateway), credentials come only from the env
# file (config fails without them, no password in the file), and published ports bind to
# 127.0.0.1. Prints OK or every problem; exit 1 on any.
#   tools/check-compose.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
problems=()
problem() { problems+=("$*"); }
command -v docker-compose >/dev/null ||
  { echo "check-compose: docker-compose is not installed (tools/ci-services.sh installs it)" >&2; exit 1; }

compose() { docker-compose --project-directory "$ROOT" -f docker-compose.yml "$@"; }
compose --env-file .env.example config -q 2>/tmp/check-compose.$$ ||
  problem "docker-compose config: $(tr '\n' ' ' </tmp/check-compose.$$)"
rm -f /tmp/check-compose.$$
# without the env file's credentials the file must not resolve
if compose --env-file /dev/null config -q >/dev/null 2>&1; then
  problem "docker-compose.yml resolves without RABBITMQ_USER/RABBITMQ_PASSWORD/REDIS_PASSWORD/ZK_REGISTRY_*: credentials must come from .env"
fi
git ls-files --error-unmatch .env >/dev/null 2>&1 && problem ".env is committed: only .env.example belongs in the repository"
grep -qx '/.env' .gitignore || problem ".gitignore does not keep .env out"
grep -Eq '^\s*[A-Z_]*PASS[A-Z_]*:\s*[^$[:space:]]|^\s*STORMSLAM_ZK_DIGEST:\s*[^$[:space:]]|amqps?://[^$:/]+:[^$@]+@|rediss?://[^$@/]*:[^$@]+@' docker-compose.yml &&
  problem "docker-compose.yml holds a literal password (take it from .env)"

config="$(compose --env-file .env.example config 2>/dev/null || true)"
storm_version="$(sed -n 's:.*<storm.version>\(.*\)</storm.version>.*:\1:p' pom.xml | head -1)"
project_version="$(sed -n '0,/<version>/s:.*<version>\(.*\)</version>.*:\1:p' pom.xml | head -1)"

# every Storm service runs the image of the Storm we build against
while read -r image; do
  [[ "$image" == "storm:$storm_version" ]] || problem "image $image, but pom.xml builds against Storm $storm_version"
done < <(grep -o 'image: storm:.*' <<<"$config" | sed 's/image: //')
grep -q "image: storm:$storm_version" <<<"$config" || problem "no storm:$storm_version image"
for service in zookeeper rabbitmq redis nimbus supervisor ui submit gateway; do
  grep -q "^  $service:" <<<"$config" || problem "no $service service"
done
for image in zookeeper rabbitmq redis; do
  grep -Eq "image: $image:[0-9]+\.[0-9]+\.[0-9]+\$" <<<"$config" ||
    problem "the $image image must be pinned to a full version"
done

# the shaded jar and the entry point
jar="topology-$project_version-storm.jar"
grep -q "/jars/$jar " <<<"$config" || problem "the submit service does not upload $jar (pom.xml's version)"
grep -q "org.stormslam.cli.cluster.SubmitTopology" <<<"$config" || problem "the submit service does not run SubmitTopology"
[[ -f cli/src/main/java/org/stormslam/cli/cluster/SubmitTopology.java ]] || problem "SubmitTopology.java is gone"
grep -q "STORM_EXT_CLASSPATH: /cli/cli-$project_version-submit.jar" <<<"$config" ||
  problem "the submit service does not put cli-$project_version-submit.jar on its classpath"

# ports: tools/cluster.sh's defaults
default() { sed -n "s/.*$1:-\([^}]*\)}.*/\1/p" tools/cluster.sh | head -1 | tr -d '"'; }
grep -q "nimbus.thrift.port=$(default CLUSTER_NIMBUS_PORT)" <<<"$config" ||
  problem "Nimbus's port is not tools/cluster.sh's $(default CLUSTER_NIMBUS_PORT)"
grep -q "supervisor.thrift.port=$(default CLUSTER_SUPERVISOR_PORT)" <<<"$config" ||
  problem "the supervisor's port is not tools/cluster.sh's $(default CLUSTER_SUPERVISOR_PORT)"
slots="$(default CLUSTER_SLOT_PORTS | sed 's/ /, /g')"
grep -q "supervisor.slots.ports=\[$slots\]" <<<"$config" || problem "the worker slots are not tools/cluster.sh's [$slots]"
while read -r published; do
  [[ "$published" == 127.0.0.1:* ]] || problem "port $published is published beyond 127.0.0.1"
done < <(sed -n '/^    ports:/,/^    [a-z]/s/^    - //p' <<<"$config")

# the broker URL's variable, as the Java and Python sides read it
env_name="$(sed -n 's/.*BROKER_URL_ENV = "\([A-Z_]*\)".*/\1/p' cli/src/main/java/org/stormslam/cli/cluster/SubmitTopology.java)"
grep -q "os.environ.get(\"$env_name\")" gateway/src/stormslam_gateway/cli.py || problem "the gateway does not read $env_name"
for service in supervisor submit gateway; do
  awk -v s="  $service:" '$0 == s { on = 1; next } /^  [a-z]/ { on = 0 } on' <<<"$config" |
    grep -q "$env_name: amqp://" || problem "$service gets no $env_name"
done

# the supervisors' workers find the checkpoint store as Checkpoints reads it
redis_env="$(sed -n 's/.*REDIS_FROM_WORKER_ENVIRONMENT = "env:\([A-Z_]*\)".*/\1/p' topology/src/main/java/org/stormslam/topology/checkpoint/Checkpoints.java)"
[[ -n "$redis_env" ]] || problem "Checkpoints names no worker variable for the Redis URL"
awk '$0 == "  supervisor:" { on = 1; next } /^  [a-z]/ { on = 0 } on' <<<"$config" |
  grep -q "$redis_env: redis://" || problem "the supervisor gets no $redis_env"

# the registry's credentials, under the variable ZkDigest and the gateway read, for the
# supervisors' workers and the gateway
zk_env="$(sed -n 's/.*String ENV = "\([A-Z_]*\)".*/\1/p' topology/src/main/java/org/stormslam/topology/discovery/ZkDigest.java)"
grep -q "^ENV = \"$zk_env\"" gateway/src/stormslam_gateway/zk_digest.py ||
  problem "the gateway does not read $zk_env"
for service in supervisor gateway; do
  awk -v s="  $service:" '$0 == s { on = 1; next } /^  [a-z]/ { on = 0 } on' <<<"$config" |
    grep -Eq "$zk_env: [^:[:space:]]+:[^[:space:]]+" || problem "$service gets no $zk_env (USER:PASSWORD)"
done

if ((${#problems[@]})); then
  printf 'check-compose: %s\n' "${problems[@]}" >&2
  exit 1
fi
echo "check-compose: OK docker-compose.yml (Storm $storm_version, $jar, ports $(default CLUSTER_NIMBUS_PORT)/$(default CLUSTER_SUPERVISOR_PORT)/[$slots], $env_name)"
