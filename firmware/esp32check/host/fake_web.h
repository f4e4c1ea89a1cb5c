// Host test double of the web-server, Update, LittleFS and core calls the OTA portal makes (declared
// in firmware/stand_in): records routes, responses, Update calls and restarts.
#pragma once

#include <ESPAsyncWebServer.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace fake {

struct Route {
  WebRequestMethodComposite method;
  ArRequestHandlerFunction on_request;
  ArUploadHandlerFunction on_upload;
};

struct Response {
  int code = 0;
  std::string type;
  std::string body;
  std::string file;  // send(FS&, path, ...)
  bool download = false;
};

struct WebState {
  std::map<std::string, Route> routes;
  ArRequestHandlerFunction not_found;
  bool server_running = false;
  bool soft_ap_ok = true;
  bool soft_ap_up = false;
  std::string soft_ap_ssid;
  int soft_ap_channel = 0;
  std::vector<std::string> existing_files;
  // Update
  bool update_begin_ok = true;
  bool update_running = false;
  size_t update_written = 0;
  size_t update_short_write_at = SIZE_MAX;  // write() returns less from this offset on
  bool update_ended = false;
  bool update_aborted = false;
  int restarts = 0;
  uint32_t now_ms = 0;
};

WebState& web();
void resetWeb();

// Runs a GET route and returns what it sent.
Response get(const std::string& uri);
// Runs a POST /update upload in `chunk`-byte pieces, then its request handler.
Response upload(const std::string& uri, const std::vector<uint8_t>& image, size_t chunk);

}  // namespace fake
