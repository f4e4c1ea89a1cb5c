#!/usr/bin/env bash
# `make docker-check`: build the image (base image made from Debian packages when missing), start
# `docker compose up station`, wait for the float to report CONNECTED over REST, fly GO, check the
# ACK, tear down. Prints one result line. Not part of `make test`.
# Env: DOCKER (client with BuildKit built in; default /usr/bin/docker, Debian's docker.io),
#      DOCKER_CA (optional CA bundle for pip/npm inside the build, passed as a build secret),
#      IMAGE (default float-station:latest), BASE_IMAGE (default float-station-base:bookworm).
set -euo pipefail
cd "$(dirname "$0")/../.."
DOCKER=${DOCKER:-$(command -v /usr/bin/docker || command -v docker)}
IMAGE=${IMAGE:-float-station:latest}
BASE_IMAGE=${BASE_IMAGE:-float-station-base:bookworm}
say() { echo "docker-check: $*"; }

# The daemon: start dockerd in the background when none answers (no systemd in these machines).
if ! "$DOCKER" info >/dev/null 2>&1; then
  command -v dockerd >/dev/null || { say "dockerd missing: install Debian's docker.io"; exit 1; }
  log=/var/tmp/float-station-dockerd.log
  say "starting dockerd (log $log)"
  nohup dockerd >"$log" 2>&1 &
  for _ in $(seq 60); do "$DOCKER" info >/dev/null 2>&1 && break; sleep 0.5; done
  "$DOCKER" info >/dev/null 2>&1 || { tail -20 "$log"; say "FAIL: dockerd did not start"; exit 1; }
fi

if "$DOCKER" compose version >/dev/null 2>&1; then
  compose=("$DOCKER" compose)
else
  compose=(docker-compose)
fi

tools/docker/base-image.sh "$BASE_IMAGE" "$DOCKER"

secret=()
if [ -n "${DOCKER_CA:-}" ]; then
  [ -r "$DOCKER_CA" ] || { say "FAIL: DOCKER_CA=$DOCKER_CA is not a readable file"; exit 1; }
  secret=(--secret "id=ca,src=$DOCKER_CA")
  say "build trusts the extra CA bundle $DOCKER_CA (build secret, not stored in the image)"
fi
t_build=$(date +%s)
DOCKER_BUILDKIT=1 "$DOCKER" build -q "${secret[@]}" --build-arg "BASE=$BASE_IMAGE" -t "$IMAGE" . >/dev/null
build_s=$(($(date +%s) - t_build))
size=$("$DOCKER" image inspect -f '{{.Size}}' "$IMAGE")
size_mb=$((size / 1000000))
say "image $IMAGE: ${size_mb} MB, built in ${build_s} s"

# A throwaway project: its own host port, data folder and control token.
project=float-station-check-$$
var=$(mktemp -d /var/tmp/float-station-check.XXXXXX)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
token=$(python3 -c 'import secrets; print(secrets.token_urlsafe(24))')
export FLOAT_STATION_HTTP_PORT=$port FLOAT_STATION_VAR=$var FLOAT_STATION_TOKEN=$token
down() {
  "${compose[@]}" -p "$project" down -v --remove-orphans >/dev/null 2>&1 || true
  rm -rf "$var"
}
trap down EXIT
t_up=$(date +%s)
"${compose[@]}" -p "$project" up -d --no-build station >/dev/null 2>&1 || {
  "${compose[@]}" -p "$project" logs station | tail -30
  say "FAIL: docker compose up station did not start"
  exit 1
}
if result=$(python3 tools/docker/fly_check.py "http://127.0.0.1:$port" "$token"); then
  total_s=$(($(date +%s) - t_up))
  say "PASS: $result"
  say "PASS: image ${size_mb} MB, build ${build_s} s, up to GO acked in ${total_s} s"
else
  "${compose[@]}" -p "$project" logs station | tail -30
  say "FAIL: $result"
  exit 1
fi
