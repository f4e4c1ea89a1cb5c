# The station with its embedded float-sim, for a team laptop that prefers containers (`make docker-check`
# builds and flies it; not needed for `make run`). Two stages: `build` has the compilers and npm; the
# runtime image has only Python, the station's venv, build/float-sim, the fit's plant library and the
# dashboard's static files.
#
# No image registry is needed: BASE is a Debian bookworm made with debootstrap + `docker import`
# (tools/docker/base-image.sh). No `# syntax=` line either: the builder's own Dockerfile frontend runs.
# Behind a TLS-intercepting proxy, pass its CA bundle as an optional build secret (never a file in
# the image): docker build --secret id=ca,src=/path/to/ca.pem .
ARG BASE=float-station-base:bookworm

FROM ${BASE} AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      python3 python3-venv g++ cmake ninja-build make libgtest-dev nlohmann-json3-dev nodejs npm \
      ca-certificates && rm -rf /var/lib/apt/lists/*
WORKDIR /app
# The extra CA, when given, is added to the image's own roots for pip and npm in that step only.
COPY pyproject.toml ./
COPY server server
RUN --mount=type=secret,id=ca,required=false \
    if [ -s /run/secrets/ca ]; then \
      cat /etc/ssl/certs/ca-certificates.crt /run/secrets/ca >/tmp/roots.pem; export PIP_CERT=/tmp/roots.pem; \
    fi; \
    python3 -m venv .venv && .venv/bin/pip install -q --no-cache-dir --disable-pip-version-check -e . \
    && rm -f /tmp/roots.pem
COPY web/package.json web/package-lock.json web/
RUN --mount=type=secret,id=ca,required=false \
    if [ -s /run/secrets/ca ]; then export NODE_EXTRA_CA_CERTS=/run/secrets/ca; fi; \
    npm ci --prefix web --omit=dev --no-audit --no-fund --loglevel=error
COPY CMakeLists.txt ./
COPY firmware firmware
# All of bench/: CMakeLists.txt adds its C++ folders (tests/container checks the copy configures).
COPY bench bench
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLOAT_FUZZ=OFF >/dev/null \
    && cmake --build build --target float-sim float_plant -j"$(nproc)" \
    && strip build/float-sim build/libfloat_plant.so

FROM ${BASE}
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends python3 \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /app
# Same paths as in the build stage: the venv's editable install points at /app/server, and the
# station finds build/float-sim, web/ and var/ from there.
COPY --from=build /app/.venv .venv
COPY --from=build /app/pyproject.toml ./
COPY --from=build /app/server server
COPY --from=build /app/build/float-sim build/float-sim
# The fit's plant (float-sim's own physics behind a C API, loaded by the station with ctypes).
COPY --from=build /app/build/libfloat_plant.so build/libfloat_plant.so
# Every page of web/ (tests/container fetches each page and all it loads from this tree).
COPY web/index.html web/
COPY web/judge web/judge
COPY web/replay web/replay
COPY web/src web/src
COPY web/styles web/styles
COPY --from=build /app/web/node_modules/chart.js/dist/chart.umd.js web/node_modules/chart.js/dist/
COPY --from=build /app/web/node_modules/chartjs-plugin-annotation/dist/chartjs-plugin-annotation.min.js \
     web/node_modules/chartjs-plugin-annotation/dist/
EXPOSE 8000
# --host 0.0.0.0 serves the LAN: set FLOAT_STATION_TOKEN so only holders of the token can command.
CMD [".venv/bin/float-station", "serve", "--host", "0.0.0.0"]
