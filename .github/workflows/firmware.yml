# Board firmware builds with PlatformIO. Needs a runner that reaches the PlatformIO registry and
# GitHub (platform, toolchain and libraries are downloaded). The host checks (core tests, float-sim,
# the adapter compile check against stand-in headers) run in `make test` / .ci/run, not here.
name: firmware

on:
  push:
  pull_request:

jobs:
  build:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        env: [espA, espA_pool, espB, espA_manual_keyboard]
        include:
          - env: espA_core3  # optional: Arduino core 3.3.x; informative only
            optional: true
    continue-on-error: ${{ matrix.optional == true }}
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - uses: actions/cache@v4
        with:
          path: |
            ~/.platformio
            .pio/libdeps
          key: pio-${{ matrix.env }}-${{ hashFiles('platformio.ini') }}
      - name: Install PlatformIO
        run: pip install "platformio==6.2.0"
      - name: Build ${{ matrix.env }}
        env:
          # CI builds carry throwaway AP credentials so the OTA path is compiled exactly as on a
          # team build; real credentials are never stored in the repository.
          FLOAT_AP_SSID: ci-float
          FLOAT_AP_PASSWORD: ci-only-not-a-secret
        run: pio run -e ${{ matrix.env }}
      - name: Firmware size
        run: pio run -e ${{ matrix.env }} -t size
      - uses: actions/upload-artifact@v4
        with:
          name: firmware-${{ matrix.env }}
          path: .pio/build/${{ matrix.env }}/firmware.bin
          if-no-files-found: error
