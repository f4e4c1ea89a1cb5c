#include "fake_wifi.h"

#include <WiFi.h>
#include <freertos/queue.h>

#include <cstring>
#include <deque>
#include <memory>

namespace fake {
namespace {
WifiState g_state;

struct Queue {
  size_t item_size;
  size_t capacity;
  std::deque<std::vector<uint8_t>> items;
};
std::vector<std::unique_ptr<Queue>> g_queues;
}  // namespace

WifiState& wifi() {
  return g_state;
}

void reset() {
  g_state = WifiState{};
  g_queues.clear();
}

void receive(const uint8_t (&src)[6], const uint8_t* data, int len, int8_t rssi) {
  if (g_state.recv_cb == nullptr) return;
#if ESP_IDF_VERSION >= ESP_IDF_VERSION_VAL(5, 0, 0)
  uint8_t src_copy[6];
  uint8_t dest[6] = {0x24, 0x6F, 0x28, 0x00, 0x00, 0x01};
  std::memcpy(src_copy, src, 6);
  wifi_pkt_rx_ctrl_t rx{};
  rx.rssi = rssi;
  esp_now_recv_info_t info{src_copy, dest, &rx};
  g_state.recv_cb(&info, data, len);
#else
  (void)rssi;  // IDF 4.4 reports no RSSI with the frame
  g_state.recv_cb(src, data, len);
#endif
}

void sendDone(const uint8_t (&dest)[6], bool delivered) {
  if (g_state.send_cb == nullptr) return;
  const esp_now_send_status_t status = delivered ? ESP_NOW_SEND_SUCCESS : ESP_NOW_SEND_FAIL;
#if ESP_IDF_VERSION >= ESP_IDF_VERSION_VAL(5, 5, 0)
  wifi_tx_info_t info{};
  info.des_addr = dest;
  g_state.send_cb(&info, status);
#else
  g_state.send_cb(dest, status);
#endif
}

void sniff(const std::vector<uint8_t>& frame, int8_t rssi, wifi_promiscuous_pkt_type_t type) {
  if (g_state.promiscuous_cb == nullptr || !g_state.promiscuous) return;
  std::vector<uint8_t> buf(sizeof(wifi_pkt_rx_ctrl_t) + frame.size());
  wifi_pkt_rx_ctrl_t rx{};
  rx.rssi = rssi;
  rx.sig_len = static_cast<unsigned>(frame.size());
  std::memcpy(buf.data(), &rx, sizeof(rx));
  std::memcpy(buf.data() + sizeof(rx), frame.data(), frame.size());
  g_state.promiscuous_cb(buf.data(), type);
}

}  // namespace fake

using fake::g_queues;
using fake::g_state;

WiFiClass WiFi;

bool WiFiClass::mode(wifi_mode_t m) {
  g_state.mode = m;
  return true;
}
bool WiFiClass::disconnect(bool, bool) {
  ++g_state.disconnects;
  return true;
}

extern "C" {
esp_err_t esp_wifi_set_channel(uint8_t primary, wifi_second_chan_t) {
  g_state.channel = primary;
  return ESP_OK;
}
esp_err_t esp_wifi_set_promiscuous(bool en) {
  g_state.promiscuous = en;
  return ESP_OK;
}
esp_err_t esp_wifi_set_promiscuous_rx_cb(wifi_promiscuous_cb_t cb) {
  g_state.promiscuous_cb = cb;
  return ESP_OK;
}
esp_err_t esp_wifi_set_promiscuous_filter(const wifi_promiscuous_filter_t* filter) {
  g_state.promiscuous_filter = filter->filter_mask;
  return ESP_OK;
}

esp_err_t esp_now_init(void) {
  g_state.espnow_initialised = true;
  ++g_state.espnow_inits;
  return ESP_OK;
}
esp_err_t esp_now_deinit(void) {
  g_state.espnow_initialised = false;
  g_state.peers.clear();
  return ESP_OK;
}
esp_err_t esp_now_register_recv_cb(esp_now_recv_cb_t cb) {
  g_state.recv_cb = cb;
  return ESP_OK;
}
esp_err_t esp_now_unregister_recv_cb(void) {
  g_state.recv_cb = nullptr;
  return ESP_OK;
}
esp_err_t esp_now_register_send_cb(esp_now_send_cb_t cb) {
  g_state.send_cb = cb;
  return ESP_OK;
}
esp_err_t esp_now_unregister_send_cb(void) {
  g_state.send_cb = nullptr;
  return ESP_OK;
}
esp_err_t esp_now_add_peer(const esp_now_peer_info_t* peer) {
  if (!g_state.espnow_initialised) return ESP_ERR_ESPNOW_NOT_INIT;
  fake::PeerRecord rec{};
  std::memcpy(rec.mac, peer->peer_addr, 6);
  rec.channel = peer->channel;
  rec.ifidx = peer->ifidx;
  rec.encrypt = peer->encrypt;
  g_state.peers.push_back(rec);
  return ESP_OK;
}
esp_err_t esp_now_send(const uint8_t* peer_addr, const uint8_t* data, size_t len) {
  if (!g_state.espnow_initialised) return ESP_ERR_ESPNOW_NOT_INIT;
  if (g_state.next_send_error != ESP_OK) {
    const esp_err_t e = g_state.next_send_error;
    g_state.next_send_error = ESP_OK;
    return e;
  }
  g_state.sent.emplace_back(data, data + len);
  if (g_state.complete_inside_send) {
    uint8_t dest[6];
    std::memcpy(dest, peer_addr, 6);
    fake::sendDone(dest, g_state.inside_send_delivered);
  }
  return ESP_OK;
}

QueueHandle_t xQueueCreate(UBaseType_t length, UBaseType_t item_size) {
  g_queues.push_back(std::make_unique<fake::Queue>(fake::Queue{item_size, length, {}}));
  return g_queues.back().get();
}
BaseType_t xQueueSend(QueueHandle_t q, const void* item, TickType_t wait) {
  auto* queue = static_cast<fake::Queue*>(q);
  g_state.last_queue_send_wait = wait;
  if (queue->items.size() >= queue->capacity) return pdFALSE;
  const auto* bytes = static_cast<const uint8_t*>(item);
  queue->items.emplace_back(bytes, bytes + queue->item_size);
  return pdTRUE;
}
BaseType_t xQueueReceive(QueueHandle_t q, void* buf, TickType_t) {
  auto* queue = static_cast<fake::Queue*>(q);
  if (queue->items.empty()) return pdFALSE;
  std::memcpy(buf, queue->items.front().data(), queue->item_size);
  queue->items.pop_front();
  return pdTRUE;
}
BaseType_t xQueueReset(QueueHandle_t q) {
  static_cast<fake::Queue*>(q)->items.clear();
  return pdPASS;
}
}
