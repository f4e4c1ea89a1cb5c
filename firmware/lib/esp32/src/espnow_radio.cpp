#include "board/espnow_radio.h"

#include <Arduino.h>
#include <WiFi.h>
#include <esp_idf_version.h>
#include <esp_now.h>
#include <esp_wifi.h>

#include <cstring>

#include "config.h"

namespace fs::board {

namespace {
constexpr size_t kMaxFrame = ESP_NOW_MAX_DATA_LEN;  // 250: ESP-NOW v1, understood by every peer
constexpr UBaseType_t kRxDepth = 8;

struct RxFrame {
  uint8_t len;
  uint8_t data[kMaxFrame];
};

// The C callbacks carry no context: the one radio that is up.
EspNowRadio* s_radio = nullptr;

#if ESP_IDF_VERSION >= ESP_IDF_VERSION_VAL(5, 0, 0)
void onRecv(const esp_now_recv_info_t* info, const uint8_t* data, int len) {
  if (s_radio == nullptr || info == nullptr) return;
  if (info->rx_ctrl != nullptr) s_radio->onPeerRssi(info->src_addr, static_cast<int8_t>(info->rx_ctrl->rssi));
  s_radio->onReceive(info->src_addr, data, len);
}
#else
void onRecv(const uint8_t* mac, const uint8_t* data, int len) {
  if (s_radio != nullptr) s_radio->onReceive(mac, data, len);
}

// IDF 4.4 gives no RSSI with the frame: sniff management frames and keep the RSSI of ESP-NOW action
// frames whose sender (addr2) is the peer.
void onPromiscuous(void* buf, wifi_promiscuous_pkt_type_t type) {
  if (s_radio == nullptr || type != WIFI_PKT_MGMT || buf == nullptr) return;
  const auto* pkt = static_cast<const wifi_promiscuous_pkt_t*>(buf);
  const uint8_t* sender = espNowActionSender(pkt->payload, pkt->rx_ctrl.sig_len);
  if (sender != nullptr) s_radio->onPeerRssi(sender, static_cast<int8_t>(pkt->rx_ctrl.rssi));
}
#endif

#if ESP_IDF_VERSION >= ESP_IDF_VERSION_VAL(5, 5, 0)
void onSend(const esp_now_send_info_t* tx_info, esp_now_send_status_t status) {
  if (s_radio != nullptr) {
    s_radio->onSent(tx_info != nullptr ? tx_info->des_addr : nullptr, status == ESP_NOW_SEND_SUCCESS);
  }
}
#else
void onSend(const uint8_t* mac, esp_now_send_status_t status) {
  if (s_radio != nullptr) s_radio->onSent(mac, status == ESP_NOW_SEND_SUCCESS);
}
#endif
}  // namespace

const uint8_t* espNowActionSender(const uint8_t* frame, size_t len) {
  constexpr size_t kHeader = 24;  // 802.11 management header; addr2 at offset 10
  if (frame == nullptr || len < kHeader + 4) return nullptr;
  const bool action = (frame[0] & 0xFC) == 0xD0;  // type management, subtype action
  const bool espnow = frame[kHeader] == 127 && frame[kHeader + 1] == 0x18 && frame[kHeader + 2] == 0xFE &&
                      frame[kHeader + 3] == 0x34;
  return action && espnow ? frame + 10 : nullptr;
}

EspNowRadio::EspNowRadio(const uint8_t (&peer_mac)[6]) {
  std::memcpy(peer_, peer_mac, sizeof(peer_));
}

bool EspNowRadio::begin() {
  if (rx_queue_ == nullptr) rx_queue_ = xQueueCreate(kRxDepth, sizeof(RxFrame));
  if (rx_queue_ == nullptr) return false;
  WiFi.mode(WIFI_STA);  // starts the radio; MAC address valid from here
  WiFi.disconnect();    // never follow an AP to another channel
  return startEspNow();
}

bool EspNowRadio::startEspNow() {
  s_radio = this;
#if ESP_IDF_VERSION < ESP_IDF_VERSION_VAL(5, 0, 0)
  // Promiscuous mode for the RSSI (and, as in the reference, around the channel change).
  wifi_promiscuous_filter_t filter = {WIFI_PROMIS_FILTER_MASK_MGMT};
  esp_wifi_set_promiscuous_filter(&filter);
  esp_wifi_set_promiscuous_rx_cb(&onPromiscuous);
  esp_wifi_set_promiscuous(true);
#endif
  esp_wifi_set_channel(config::ESPNOW_CHANNEL, WIFI_SECOND_CHAN_NONE);
  if (esp_now_init() != ESP_OK) return false;
  esp_now_register_recv_cb(&onRecv);
  esp_now_register_send_cb(&onSend);

  esp_now_peer_info_t peer = {};
  std::memcpy(peer.peer_addr, peer_, sizeof(peer_));
  peer.channel = config::ESPNOW_CHANNEL;
  peer.ifidx = WIFI_IF_STA;
#ifdef FS_ESPNOW_LMK
  // Optional link encryption: the same 16-character key on ESPA and ESPB, from the build (e.g.
  // PlatformIO build_flags -DFS_ESPNOW_LMK=\"...\" from an uncommitted env file), never from the repo.
  // Frames from a station without the key are then dropped by the WiFi stack, not just by the MAC check.
  static_assert(sizeof(FS_ESPNOW_LMK) - 1 == ESP_NOW_KEY_LEN, "FS_ESPNOW_LMK must be 16 characters");
  std::memcpy(peer.lmk, FS_ESPNOW_LMK, ESP_NOW_KEY_LEN);
  peer.encrypt = true;
#else
  peer.encrypt = false;  // the peer MAC check in onReceive() still drops frames of any other sender
#endif
  const esp_err_t added = esp_now_add_peer(&peer);
  up_ = added == ESP_OK || added == ESP_ERR_ESPNOW_EXIST;
  return up_;
}

void EspNowRadio::suspend() {
  if (!up_) return;
  up_ = false;
#if ESP_IDF_VERSION < ESP_IDF_VERSION_VAL(5, 0, 0)
  esp_wifi_set_promiscuous(false);
#endif
  esp_now_unregister_recv_cb();
  esp_now_unregister_send_cb();
  esp_now_deinit();
  // A frame in flight gets no callback any more: report it failed rather than pending forever.
  last_delivered_.store(false);
  completed_.store(sent_.load());
}

bool EspNowRadio::resume() {
  if (up_) return true;
  WiFi.mode(WIFI_STA);
  WiFi.disconnect();
  if (rx_queue_ != nullptr) xQueueReset(rx_queue_);
  return startEspNow();
}

bool EspNowRadio::send(const uint8_t* data, size_t len) {
  if (!up_ || data == nullptr || len == 0 || len > kMaxFrame) return false;
  // Count before sending: the callback can run before esp_now_send returns.
  sent_.fetch_add(1);
  if (esp_now_send(peer_, data, len) != ESP_OK) {  // NO_MEM etc.: not queued, no callback follows
    sent_.fetch_sub(1);
    return false;
  }
  return true;
}

hal::SendResult EspNowRadio::sendResult() const {
  const uint32_t sent = sent_.load();
  if (sent == 0) return hal::SendResult::Idle;
  if (completed_.load() < sent) return hal::SendResult::Pending;
  return last_delivered_.load() ? hal::SendResult::Delivered : hal::SendResult::Failed;
}

size_t EspNowRadio::receive(uint8_t* buf, size_t cap) {
  if (rx_queue_ == nullptr) return 0;
  RxFrame frame;
  if (xQueueReceive(rx_queue_, &frame, 0) != pdTRUE) return 0;
  const size_t n = frame.len < cap ? frame.len : cap;
  std::memcpy(buf, frame.data, n);
  return n;
}

void EspNowRadio::onReceive(const uint8_t* src_mac, const uint8_t* data, int len) {
  if (src_mac == nullptr || data == nullptr || std::memcmp(src_mac, peer_, sizeof(peer_)) != 0) return;
  if (len <= 0 || static_cast<size_t>(len) > kMaxFrame) return;
  RxFrame frame;
  frame.len = static_cast<uint8_t>(len);
  std::memcpy(frame.data, data, static_cast<size_t>(len));
  if (xQueueSend(rx_queue_, &frame, 0) != pdTRUE) dropped_.fetch_add(1);  // never block the WiFi task
}

void EspNowRadio::onSent(const uint8_t* dest_mac, bool delivered) {
  if (dest_mac != nullptr && std::memcmp(dest_mac, peer_, sizeof(peer_)) != 0) return;
  last_delivered_.store(delivered);  // before the count, which publishes it
  completed_.fetch_add(1);
}

void EspNowRadio::onPeerRssi(const uint8_t* src_mac, int8_t rssi) {
  if (src_mac != nullptr && std::memcmp(src_mac, peer_, sizeof(peer_)) == 0) rssi_.store(rssi);
}

}  // namespace fs::board
