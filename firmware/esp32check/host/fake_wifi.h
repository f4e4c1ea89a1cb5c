// Host test double of the WiFi/ESP-NOW/FreeRTOS-queue calls the ESP-NOW adapter makes, declared in
// firmware/stand_in. It records what the adapter configured and lets a test play the WiFi task:
// deliver frames, report send results, feed the promiscuous sniffer. Not a model of the radio.
#pragma once

#include <esp_now.h>
#include <esp_wifi.h>
#include <freertos/FreeRTOS.h>

#include <cstdint>
#include <vector>

namespace fake {

struct PeerRecord {
  uint8_t mac[6];
  uint8_t channel;
  wifi_interface_t ifidx;
  bool encrypt;
};

struct WifiState {
  wifi_mode_t mode = WIFI_MODE_NULL;
  int disconnects = 0;
  uint8_t channel = 0;
  bool promiscuous = false;
  wifi_promiscuous_cb_t promiscuous_cb = nullptr;
  uint32_t promiscuous_filter = 0;
  bool espnow_initialised = false;
  int espnow_inits = 0;
  esp_now_recv_cb_t recv_cb = nullptr;
  esp_now_send_cb_t send_cb = nullptr;
  std::vector<PeerRecord> peers;
  std::vector<std::vector<uint8_t>> sent;
  esp_err_t next_send_error = ESP_OK;  // returned by the next esp_now_send
  bool complete_inside_send = false;   // run the send callback before esp_now_send returns
  bool inside_send_delivered = true;
  TickType_t last_queue_send_wait = 1;  // the wait the adapter passed to xQueueSend
};

WifiState& wifi();
void reset();

// The WiFi task's side.
void receive(const uint8_t (&src)[6], const uint8_t* data, int len, int8_t rssi);
void sendDone(const uint8_t (&dest)[6], bool delivered);
void sniff(const std::vector<uint8_t>& frame, int8_t rssi, wifi_promiscuous_pkt_type_t type);

}  // namespace fake
