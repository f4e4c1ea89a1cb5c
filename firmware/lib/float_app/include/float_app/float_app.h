// ESPA's application: the command cycle, the mission and the bench services, as one non-blocking
// state machine ticked with the current time. It reaches hardware only through FloatHardware.
#pragma once

#include <cstdint>

#include "hal/console.h"
#include "hal/led.h"
#include "hal/ota.h"
#include "hal/radio.h"
#include "hal/sensors.h"
#include "hal/stepper.h"
#include "hal/storage.h"

namespace fs::espa {

struct FloatHardware {
  hal::Radio& radio;
  hal::Stepper& stepper;
  hal::PressureSensor& pressure;
  hal::RangeSensor& range;
  hal::Battery& battery;
  hal::FileStore& files;
  hal::KeyValueStore& settings;
  hal::RgbLed& led;
  hal::Console& console;          // ESPA's own USB serial (bench commands, logs)
  hal::OtaPortal* ota = nullptr;  // TRY_UPLOAD's service window; nullptr: TRY_UPLOAD is refused
};

class FloatApp {
 public:
  explicit FloatApp(const FloatHardware& hw);
  ~FloatApp();
  FloatApp(const FloatApp&) = delete;
  FloatApp& operator=(const FloatApp&) = delete;

  void begin(uint32_t now_ms);  // boot: mount state, start homing
  void tick(uint32_t now_ms);   // returns at once; call every few milliseconds
  // The mission's last hold is over (the sequencer is in its surface wait or done): float-sim lifts
  // the ice sheet then, exactly at the end of the last judged hold. False before the first GO.
  bool missionHoldsOver() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace fs::espa
