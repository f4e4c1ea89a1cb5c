# The station with its embedded simulator, for a team laptop that prefers containers. Not needed for
# `make run`; nothing in CI builds it.
FROM debian:bookworm-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 python3-venv python3-pip g++ cmake ninja-build make git libgtest-dev nlohmann-json3-dev \
      nodejs npm ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /app
COPY . .
RUN make setup
EXPOSE 8000
# --host 0.0.0.0 serves the LAN: set FLOAT_STATION_TOKEN so only holders of the token can command.
CMD [".venv/bin/float-station", "serve", "--host", "0.0.0.0"]
