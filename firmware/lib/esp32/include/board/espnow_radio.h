// hal::Radio on ESP-NOW: WiFi STA on channel 1, one unencrypted unicast peer.
//
// ESP-NOW's callbacks run in the WiFi task and take no user pointer, so the adapter registers itself
// as the single active radio (file-static in the .cpp) and its callbacks only copy: received frames
// from the configured peer go into a FreeRTOS queue, send results into atomics. Everything else runs
// in loop().
//
// Core 2.x (IDF 4.4) and 3.x (IDF 5.x) differ in both callback signatures (see esp32-api.md §9); both
// are handled behind ESP_IDF_VERSION guards. RSSI: from the receive info on IDF 5; on IDF 4.4 from a
// promiscuous-mode callback that matches ESP-NOW action frames by sender address (addr2).
#pragma once

#include <freertos/FreeRTOS.h>
#include <freertos/queue.h>

#include <atomic>
#include <cstdint>

#include "hal/radio.h"

namespace fs::board {

// ESP-NOW frames are 802.11 management action frames (category 127, Espressif OUI 18:FE:34). For
// such a frame of `len` captured bytes returns its sender address (addr2); nullptr otherwise. Used
// for the RSSI on IDF 4.4, where the receive callback carries none.
const uint8_t* espNowActionSender(const uint8_t* frame, size_t len);

class EspNowRadio : public hal::Radio {
 public:
  explicit EspNowRadio(const uint8_t (&peer_mac)[6]);

  // WiFi STA, channel, esp_now_init, callbacks, peer. false: ESP-NOW could not start (send() then
  // refuses every frame).
  bool begin();
  // For the OTA window: ESP-NOW off (WiFi left to the caller), and back on with the same settings.
  void suspend();
  bool resume();
  bool up() const { return up_; }
  uint32_t droppedFrames() const { return dropped_.load(); }

  bool send(const uint8_t* data, size_t len) override;
  hal::SendResult sendResult() const override;
  size_t receive(uint8_t* buf, size_t cap) override;
  int8_t lastRssi() const override { return rssi_.load(); }

  // Called from the WiFi task by the file-static callbacks.
  void onReceive(const uint8_t* src_mac, const uint8_t* data, int len);
  void onSent(const uint8_t* dest_mac, bool delivered);
  void onPeerRssi(const uint8_t* src_mac, int8_t rssi);

 private:
  bool startEspNow();

  uint8_t peer_[6];
  QueueHandle_t rx_queue_ = nullptr;
  bool up_ = false;
  std::atomic<uint32_t> sent_{0};       // frames accepted by esp_now_send
  std::atomic<uint32_t> completed_{0};  // send callbacks for them
  std::atomic<bool> last_delivered_{false};
  std::atomic<uint32_t> dropped_{0};  // frames lost to a full queue
  std::atomic<int8_t> rssi_{0};
};

}  // namespace fs::board
