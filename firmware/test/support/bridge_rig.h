// ESPB's BridgeApp on the test doubles, booted at t = 0 with its boot lines read: the fixture the
// bridge's suites (bridge_test, the fuzz regressions' line injection) start from.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>

#include "bridge/bridge_app.h"
#include "support/fakes.h"

namespace fs::test {

class BridgeRig : public ::testing::Test {
 protected:
  FakeRadio radio;
  FakeConsole usb;
  FakeStatusLed led;
  espb::BridgeApp app{espb::BridgeHardware{radio, usb, led}};
  uint32_t now = 0;

  void SetUp() override {
    app.begin(now);
    usb.takeLines();
  }
};

}  // namespace fs::test
