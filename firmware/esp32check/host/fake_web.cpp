#include "fake_web.h"

#include <LittleFS.h>
#include <Update.h>
#include <WiFi.h>

#include <algorithm>
#include <cstring>

namespace fake {
namespace {
WebState g_web;
std::map<const AsyncWebServerRequest*, Response> g_responses;
std::map<const String*, std::string> g_strings;  // String has no storage of its own in the stand-in
AsyncCallbackWebHandler* g_handler = nullptr;
}  // namespace

WebState& web() {
  return g_web;
}
void resetWeb() {
  g_web = WebState{};
  g_responses.clear();
}

Response get(const std::string& uri) {
  AsyncWebServerRequest req;
  auto it = g_web.routes.find(uri);
  if (it == g_web.routes.end()) {
    g_web.not_found(&req);
  } else {
    it->second.on_request(&req);
  }
  Response r = g_responses[&req];
  g_responses.erase(&req);
  return r;
}

Response upload(const std::string& uri, const std::vector<uint8_t>& image, size_t chunk) {
  AsyncWebServerRequest req;
  Route& route = g_web.routes.at(uri);
  std::vector<uint8_t> data(image);
  const String name("firmware.bin");
  for (size_t index = 0; index < data.size(); index += chunk) {
    const size_t len = std::min(chunk, data.size() - index);
    route.on_upload(&req, name, index, data.data() + index, len, index + len == data.size());
  }
  route.on_request(&req);
  Response r = g_responses[&req];
  g_responses.erase(&req);
  return r;
}

}  // namespace fake

using fake::g_web;

// ---- core ------------------------------------------------------------------------------------------
unsigned long millis() {
  return g_web.now_ms;
}
EspClass ESP;
void EspClass::restart() {
  ++g_web.restarts;
}
extern "C" void vPortEnterCritical(portMUX_TYPE*) {}
extern "C" void vPortExitCritical(portMUX_TYPE*) {}

String::String(const char* cstr) {
  fake::g_strings[this] = cstr != nullptr ? cstr : "";
}
String::String(const String& str) {
  fake::g_strings[this] = fake::g_strings[&str];
}
String::~String() {
  fake::g_strings.erase(this);
}
const char* String::c_str() const {
  return fake::g_strings[this].c_str();
}

IPAddress::IPAddress() {}
String IPAddress::toString() const {
  return String("192.168.4.1");
}

bool WiFiClass::softAP(const char* ssid, const char*, int channel, int, int, bool) {
  if (!g_web.soft_ap_ok) return false;
  g_web.soft_ap_up = true;
  g_web.soft_ap_ssid = ssid;
  g_web.soft_ap_channel = channel;
  return true;
}
bool WiFiClass::softAPdisconnect(bool) {
  g_web.soft_ap_up = false;
  return true;
}
IPAddress WiFiClass::softAPIP() {
  return IPAddress();
}

// ---- LittleFS -------------------------------------------------------------------------------------
fs::LittleFSFS LittleFS;
fs::LittleFSFS::LittleFSFS() {}
bool fs::FS::exists(const char* path) {
  return std::find(g_web.existing_files.begin(), g_web.existing_files.end(), path) !=
         g_web.existing_files.end();
}

// ---- Update ---------------------------------------------------------------------------------------
UpdateClass Update;
UpdateClass::UpdateClass() {}
bool UpdateClass::begin(size_t, int command, int, uint8_t, const char*) {
  if (!g_web.update_begin_ok || command != U_FLASH) return false;
  g_web.update_running = true;
  g_web.update_written = 0;
  return true;
}
size_t UpdateClass::write(uint8_t*, size_t len) {
  if (g_web.update_written + len > g_web.update_short_write_at) return 0;
  g_web.update_written += len;
  return len;
}
bool UpdateClass::end(bool) {
  g_web.update_ended = true;
  g_web.update_running = false;
  return true;
}
void UpdateClass::abort() {
  g_web.update_aborted = true;
  g_web.update_running = false;
}
bool UpdateClass::hasError() {
  return g_web.update_aborted;
}
const char* UpdateClass::errorString() {
  return "Aborted";
}
bool UpdateClass::isRunning() {
  return g_web.update_running;
}

// ---- ESPAsyncWebServer ----------------------------------------------------------------------------
AsyncCallbackWebHandler::~AsyncCallbackWebHandler() {}
AsyncWebServer::AsyncWebServer(uint16_t) {}
AsyncWebServer::~AsyncWebServer() {}
void AsyncWebServer::begin() {
  g_web.server_running = true;
}
void AsyncWebServer::end() {
  g_web.server_running = false;
}
AsyncCallbackWebHandler& AsyncWebServer::on(const char* uri, WebRequestMethodComposite method,
                                            ArRequestHandlerFunction onRequest,
                                            ArUploadHandlerFunction onUpload, ArBodyHandlerFunction) {
  g_web.routes[uri] = fake::Route{method, onRequest, onUpload};
  static AsyncCallbackWebHandler handler;
  fake::g_handler = &handler;
  return handler;
}
void AsyncWebServer::onNotFound(ArRequestHandlerFunction fn) {
  g_web.not_found = fn;
}

void AsyncWebServerRequest::send(int code, const char* contentType, const char* content,
                                 AwsTemplateProcessor) {
  fake::Response& r = fake::g_responses[this];
  r.code = code;
  r.type = contentType;
  r.body = content;
}
void AsyncWebServerRequest::send(fs::FS&, const String& path, const char* contentType, bool download,
                                 AwsTemplateProcessor) {
  fake::Response& r = fake::g_responses[this];
  r.code = 200;
  r.type = contentType;
  r.file = path.c_str();
  r.download = download;
}
