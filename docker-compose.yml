# `docker compose up station` runs the station on the simulated float at http://localhost:8000;
# `docker compose up station-hw` uses a real ESPB on /dev/ttyUSB0. Missions persist in ./var.
# `init: true`: a small init is PID 1 and reaps children; the station is its child, float-sim the
# station's. FLOAT_STATION_HTTP_PORT and FLOAT_STATION_VAR move the host port and the data folder;
# FLOAT_STATION_SIM_SPEED flies the simulated float N x faster (`make docker-check` flies at 10x).
services:
  station:
    build: .
    image: float-station:latest
    init: true
    ports: ["127.0.0.1:${FLOAT_STATION_HTTP_PORT:-8000}:8000"]
    environment:
      FLOAT_STATION_DB: /app/var/station.sqlite3
      FLOAT_STATION_TOKEN: ${FLOAT_STATION_TOKEN:-}
    volumes: ["${FLOAT_STATION_VAR:-./var}:/app/var"]
    command: [".venv/bin/float-station", "serve", "--host", "0.0.0.0", "--sim-speed", "${FLOAT_STATION_SIM_SPEED:-1}"]
  station-hw:
    build: .
    image: float-station:latest
    init: true
    ports: ["127.0.0.1:${FLOAT_STATION_HTTP_PORT:-8000}:8000"]
    devices: ["/dev/ttyUSB0:/dev/ttyUSB0"]
    environment:
      FLOAT_STATION_DB: /app/var/station.sqlite3
      FLOAT_STATION_TOKEN: ${FLOAT_STATION_TOKEN:-}
    volumes: ["${FLOAT_STATION_VAR:-./var}:/app/var"]
    command: [".venv/bin/float-station", "serve", "--host", "0.0.0.0", "--serial", "/dev/ttyUSB0"]
