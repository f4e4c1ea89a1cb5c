# `docker compose up station` runs the station on the simulated float at http://localhost:8000;
# `docker compose up station-hw` uses a real ESPB on /dev/ttyUSB0. Missions persist in ./var.
services:
  station:
    build: .
    ports: ["127.0.0.1:8000:8000"]
    environment:
      FLOAT_STATION_DB: /app/var/station.sqlite3
      FLOAT_STATION_TOKEN: ${FLOAT_STATION_TOKEN:-}
    volumes: ["./var:/app/var"]
  station-hw:
    build: .
    ports: ["127.0.0.1:8000:8000"]
    devices: ["/dev/ttyUSB0:/dev/ttyUSB0"]
    environment:
      FLOAT_STATION_DB: /app/var/station.sqlite3
      FLOAT_STATION_TOKEN: ${FLOAT_STATION_TOKEN:-}
    volumes: ["./var:/app/var"]
    command: [".venv/bin/float-station", "serve", "--host", "0.0.0.0", "--port", "/dev/ttyUSB0"]
