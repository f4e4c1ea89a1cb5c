#!/usr/bin/env bash
# `make docker-check`: build the image (base image made from Debian packages when missing), start
# `docker compose up station`, reach it through the published port, then inside the container fly a
# whole mission (GO, the dive, back with data), download it, read its CSV, open its replay, judges'
# and dashboard pages with all they load, and fit float-sim's plant to the float's flash log
# (tools/docker/fly_check.py, run by the image's own python3); tear down. Not part of `make test`.
# Env: DOCKER (client with BuildKit built in; default /usr/bin/docker, Debian's docker.io),
#      DOCKER_CA (optional CA bundle for pip/npm inside the build, passed as a build secret),
#      IMAGE (default float-station:latest), BASE_IMAGE (default float-station-base:bookworm),
#      SIM_SPEED (the simulated float's pace in the check, default 10).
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
export FLOAT_STATION_SIM_SPEED=${SIM_SPEED:-10}
down() {
  "${compose[@]}" -p "$project" down -v --remove-orphans >/dev/null 2>&1 || true
  rm -rf "$var"
}
trap down EXIT
fail() {
  "${compose[@]}" -p "$project" logs station | tail -30
  say "FAIL: $*"
  exit 1
}
t_up=$(date +%s)
"${compose[@]}" -p "$project" up -d --no-build station >/dev/null 2>&1 || fail "docker compose up station did not start"

# From the host: the published port answers (the station sees the host as another computer).
python3 - "http://127.0.0.1:$port/api/v1/status" <<'PY' || fail "the station did not answer on the published port"
import sys, time, urllib.request
for _ in range(240):
    try:
        urllib.request.urlopen(sys.argv[1], timeout=5).read()
        break
    except OSError:
        time.sleep(0.5)
else:
    sys.exit(1)
PY

# Inside the container: the whole mission, its download, pages and fit (the image's own python3).
if result=$("${compose[@]}" -p "$project" exec -T station python3 - http://127.0.0.1:8000 "$token" \
    /app/var/sim/flash/mission/current_profile.csv <tools/docker/fly_check.py); then
  total_s=$(($(date +%s) - t_up))
  say "PASS: $result"
  say "PASS: image ${size_mb} MB, build ${build_s} s, up to mission downloaded, replayed and fitted in ${total_s} s (float-sim at ${FLOAT_STATION_SIM_SPEED}x)"
else
  fail "$result"
fi
