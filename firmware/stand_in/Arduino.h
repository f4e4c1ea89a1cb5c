// Stand-in: the parts of arduino-esp32's Arduino.h (cores/esp32) the adapters use: timing, GPIO,
// LEDC (2.x channel API or 3.x pin API), Print/Stream, String, HardwareSerial, ESP.
#pragma once

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "esp_arduino_version.h"
#include "freertos/FreeRTOS.h"
#include "freertos/queue.h"
#include "freertos/semphr.h"
#include "freertos/task.h"

#define HIGH 0x1
#define LOW 0x0
#define INPUT 0x01
#define OUTPUT 0x03
#define INPUT_PULLUP 0x05

unsigned long millis();
unsigned long micros();
void delay(uint32_t ms);
void delayMicroseconds(uint32_t us);
void yield();

void pinMode(uint8_t pin, uint8_t mode);
void digitalWrite(uint8_t pin, uint8_t val);
int digitalRead(uint8_t pin);

#if ESP_ARDUINO_VERSION_MAJOR >= 3
bool ledcAttach(uint8_t pin, uint32_t freq, uint8_t resolution);
bool ledcWrite(uint8_t pin, uint32_t duty);
bool ledcDetach(uint8_t pin);
#else
uint32_t ledcSetup(uint8_t channel, uint32_t freq, uint8_t resolution_bits);
void ledcAttachPin(uint8_t pin, uint8_t channel);
void ledcWrite(uint8_t channel, uint32_t duty);
void ledcDetachPin(uint8_t pin);
#endif

class String {
 public:
  String(const char* cstr = "");
  String(const String& str);
  explicit String(int value, unsigned char base = 10);
  explicit String(unsigned long value, unsigned char base = 10);
  ~String();
  String& operator=(const String& rhs);
  String& operator=(const char* cstr);
  const char* c_str() const;
  unsigned int length() const;
  bool isEmpty() const;
  bool concat(const char* cstr);
  String& operator+=(const char* cstr);
  bool operator==(const char* cstr) const;
};

class Print {
 public:
  virtual ~Print();
  virtual size_t write(uint8_t) = 0;
  virtual size_t write(const uint8_t* buffer, size_t size);
  virtual int availableForWrite();
  size_t write(const char* str);
  size_t print(const char str[]);
  size_t print(const String& s);
  size_t println(const char str[]);
  size_t println(const String& s);
  size_t printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  virtual void flush();
};

class Stream : public Print {
 public:
  virtual int available() = 0;
  virtual int read() = 0;
  virtual int peek() = 0;
  void setTimeout(unsigned long timeout);
};

#define SERIAL_8N1 0x800001c

class HardwareSerial : public Stream {
 public:
  void begin(unsigned long baud, uint32_t config = SERIAL_8N1, int8_t rxPin = -1, int8_t txPin = -1,
             bool invert = false, unsigned long timeout_ms = 20000UL, uint8_t rxfifo_full_thrhd = 112);
  void end();
  size_t setRxBufferSize(size_t new_size);
  size_t setTxBufferSize(size_t new_size);
  int available() override;
  int availableForWrite() override;
  int peek() override;
  int read() override;
  size_t read(uint8_t* buffer, size_t size);
  size_t write(uint8_t) override;
  size_t write(const uint8_t* buffer, size_t size) override;
  void flush() override;
  operator bool() const;
};
extern HardwareSerial Serial;

class EspClass {
 public:
  void restart();
  uint32_t getFreeHeap();
  uint64_t getEfuseMac();
};
extern EspClass ESP;
