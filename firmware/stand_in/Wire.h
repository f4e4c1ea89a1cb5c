// Stand-in: arduino-esp32 TwoWire (libraries/Wire). begin() takes int pins and returns bool in
// core 2.x and 3.x; transactions take the bus lock, so several tasks may share the bus.
#pragma once

#include "Arduino.h"

class TwoWire : public Stream {
 public:
  explicit TwoWire(uint8_t bus_num);
  bool begin(int sda = -1, int scl = -1, uint32_t frequency = 0);
  bool end();
  bool setClock(uint32_t frequency);
  uint32_t getClock();
  void setTimeOut(uint16_t timeOutMillis);
  void beginTransmission(uint16_t address);
  void beginTransmission(uint8_t address);
  void beginTransmission(int address);
  uint8_t endTransmission(bool sendStop);
  uint8_t endTransmission();
  uint8_t requestFrom(uint16_t address, uint8_t size, bool sendStop);
  uint8_t requestFrom(uint8_t address, uint8_t size);
  size_t write(uint8_t) override;
  size_t write(const uint8_t* data, size_t quantity) override;
  int available() override;
  int read() override;
  int peek() override;
  void flush() override;
};
extern TwoWire Wire;
