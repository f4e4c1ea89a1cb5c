// Stand-in: arduino-esp32 WiFiClass (libraries/WiFi), the calls the adapters make.
#pragma once

#include "Arduino.h"
#include "IPAddress.h"
#include "esp_wifi_types.h"

#define WIFI_OFF WIFI_MODE_NULL
#define WIFI_STA WIFI_MODE_STA
#define WIFI_AP WIFI_MODE_AP
#define WIFI_AP_STA WIFI_MODE_APSTA

class WiFiClass {
 public:
  bool mode(wifi_mode_t m);
  wifi_mode_t getMode();
  bool disconnect(bool wifioff = false, bool eraseap = false);
  bool softAP(const char* ssid, const char* passphrase = nullptr, int channel = 1, int ssid_hidden = 0,
              int max_connection = 4, bool ftm_responder = false);
  bool softAPdisconnect(bool wifioff = false);
  IPAddress softAPIP();
  String macAddress();
};
extern WiFiClass WiFi;
