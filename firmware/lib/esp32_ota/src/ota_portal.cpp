#include "board/ota_portal.h"

#include <Arduino.h>
#include <LittleFS.h>
#include <Update.h>
#include <WiFi.h>

#include <cstdio>
#include <cstring>

#include "board/espnow_radio.h"
#include "config.h"

#ifndef FLOAT_AP_SSID
#define FLOAT_AP_SSID ""
#endif
#ifndef FLOAT_AP_PASSWORD
#define FLOAT_AP_PASSWORD ""
#endif

namespace fs::board {

namespace {
constexpr uint16_t kHttpPort = 80;
constexpr uint32_t kRebootDelayMs = 1000;  // lets the "rebooting" response reach the browser

constexpr const char* kIndexHtml =
    "<!doctype html><html><head><meta charset=utf-8><title>Float service window</title></head><body>"
    "<h1>Float service window</h1>"
    "<p><a href=/log.csv>Mission log (CSV)</a> &middot; <a href=/status.json>Status (JSON)</a></p>"
    "<form method=POST action=/update enctype=multipart/form-data>"
    "<p>Firmware image (.bin): <input type=file name=firmware accept=.bin></p>"
    "<p><button>Upload and reboot</button></p></form></body></html>";
}  // namespace

OtaPortal::OtaPortal(EspNowRadio& radio, hal::Console& console)
    : radio_(radio), console_(console), server_(kHttpPort) {}

void OtaPortal::say(const char* text) {
  // ESPA console log-line form.
  console_.write("# ", 2);
  console_.write(text, std::strlen(text));
  console_.write("\r\n", 2);
}

bool OtaPortal::open(const char* log_path) {
  if (open_) return true;
  const size_t pass_len = std::strlen(FLOAT_AP_PASSWORD);
  if (std::strlen(FLOAT_AP_SSID) == 0 || pass_len < 8 || pass_len > 63) {
    say("OTA: refused: build with FLOAT_AP_SSID and FLOAT_AP_PASSWORD (8-63 characters) set");
    return false;
  }
  std::snprintf(log_path_, sizeof(log_path_), "%s", log_path != nullptr ? log_path : "");
  registerRoutes();

  radio_.suspend();
  WiFi.mode(WIFI_AP);
  if (!WiFi.softAP(FLOAT_AP_SSID, FLOAT_AP_PASSWORD, config::ESPNOW_CHANNEL)) {
    say("OTA: access point failed to start; ESP-NOW restored");
    radio_.resume();
    return false;
  }
  server_.begin();
  open_ = true;
  char line[96];
  std::snprintf(line, sizeof(line), "OTA: join \"%s\", then open http://%s/", FLOAT_AP_SSID,
                WiFi.softAPIP().toString().c_str());
  say(line);
  return true;
}

void OtaPortal::close() {
  if (!open_) return;
  server_.end();
  if (Update.isRunning()) Update.abort();  // an unfinished upload leaves the running image alone
  WiFi.softAPdisconnect(true);
  open_ = false;
  say(radio_.resume() ? "OTA: closed; ESP-NOW restored" : "OTA: closed; ESP-NOW failed to restart");
}

void OtaPortal::setStatusJson(const char* json) {
  if (json == nullptr) json = "{}";
  const size_t n = strnlen(json, sizeof(status_json_) - 1);
  // Only a copy inside the critical section: nothing there may block or take a lock.
  portENTER_CRITICAL(&status_lock_);
  std::memcpy(status_json_, json, n);
  status_json_[n] = '\0';
  portEXIT_CRITICAL(&status_lock_);
}

void OtaPortal::poll() {
  if (reboot_requested_.exchange(false)) {
    reboot_at_ms_ = static_cast<uint32_t>(millis()) + kRebootDelayMs;
    if (reboot_at_ms_ == 0) reboot_at_ms_ = 1;
    say("OTA: new firmware written; rebooting");
  }
  if (reboot_at_ms_ != 0 && static_cast<int32_t>(static_cast<uint32_t>(millis()) - reboot_at_ms_) >= 0) {
    ESP.restart();
  }
}

void OtaPortal::handleUpload(const String& filename, size_t index, uint8_t* data, size_t len, bool final) {
  (void)filename;
  if (index == 0) {
    upload_ok_.store(false);
    if (!Update.begin(UPDATE_SIZE_UNKNOWN, U_FLASH)) return;
  }
  if (!Update.isRunning()) return;
  if (len > 0 && Update.write(data, len) != len) {
    Update.abort();
    return;
  }
  if (final) upload_ok_.store(Update.end(true));
}

void OtaPortal::registerRoutes() {
  if (routes_) return;
  routes_ = true;
  server_.on("/", HTTP_GET, [](AsyncWebServerRequest* req) { req->send(200, "text/html", kIndexHtml); });
  server_.on("/status.json", HTTP_GET, [this](AsyncWebServerRequest* req) {
    char copy[sizeof(status_json_)];
    portENTER_CRITICAL(&status_lock_);
    std::memcpy(copy, status_json_, sizeof(copy));
    portEXIT_CRITICAL(&status_lock_);
    req->send(200, "application/json", copy);
  });
  server_.on("/log.csv", HTTP_GET, [this](AsyncWebServerRequest* req) {
    if (log_path_[0] == '\0' || !LittleFS.exists(log_path_)) {
      req->send(404, "text/plain", "no mission log on the float");
      return;
    }
    req->send(LittleFS, log_path_, "text/csv", /*download=*/true);
  });
  server_.on(
      "/update", HTTP_POST,
      [this](AsyncWebServerRequest* req) {
        if (upload_ok_.load()) {
          req->send(200, "text/plain", "firmware accepted; the float reboots in a second");
          reboot_requested_.store(true);
        } else {
          req->send(500, "text/plain", Update.hasError() ? Update.errorString() : "upload incomplete");
        }
      },
      [this](AsyncWebServerRequest* req, const String& filename, size_t index, uint8_t* data, size_t len,
             bool final) {
        (void)req;
        handleUpload(filename, index, data, len, final);
      });
  server_.onNotFound([](AsyncWebServerRequest* req) {
    req->send(404, "text/plain", "not found; try /, /log.csv, /status.json or POST /update");
  });
}

}  // namespace fs::board
