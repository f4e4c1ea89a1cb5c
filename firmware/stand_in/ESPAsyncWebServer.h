// Stand-in: ESP32Async/ESPAsyncWebServer 3.x (ESPAsyncWebServer.h), the server, request and
// handler types the OTA portal uses. Callbacks run in the async_tcp task.
#pragma once

#include <functional>

#include "Arduino.h"
#include "AsyncTCP.h"
#include "FS.h"

typedef enum {
  HTTP_GET = 0b00000001,
  HTTP_POST = 0b00000010,
  HTTP_DELETE = 0b00000100,
  HTTP_PUT = 0b00001000,
  HTTP_PATCH = 0b00010000,
  HTTP_HEAD = 0b00100000,
  HTTP_OPTIONS = 0b01000000,
  HTTP_ANY = 0b01111111,
} WebRequestMethod;
typedef uint8_t WebRequestMethodComposite;
typedef std::function<void(void)> ArDisconnectHandler;
typedef std::function<String(const String&)> AwsTemplateProcessor;

class AsyncWebServerResponse {
 public:
  virtual ~AsyncWebServerResponse();
  bool addHeader(const char* name, const char* value, bool replaceExisting = true);
};

class AsyncWebServerRequest {
 public:
  const String& url() const;
  void onDisconnect(ArDisconnectHandler fn);
  void send(AsyncWebServerResponse* response);
  void send(int code, const char* contentType = "", const char* content = "",
            AwsTemplateProcessor callback = nullptr);
  void send(fs::FS& fs, const String& path, const char* contentType = "", bool download = false,
            AwsTemplateProcessor callback = nullptr);
  AsyncWebServerResponse* beginResponse(int code, const char* contentType = "", const char* content = "",
                                        AwsTemplateProcessor callback = nullptr);
  void redirect(const char* url, int code = 302);
};

typedef std::function<void(AsyncWebServerRequest* request)> ArRequestHandlerFunction;
typedef std::function<void(AsyncWebServerRequest* request, const String& filename, size_t index,
                           uint8_t* data, size_t len, bool final)>
    ArUploadHandlerFunction;
typedef std::function<void(AsyncWebServerRequest* request, uint8_t* data, size_t len, size_t index,
                           size_t total)>
    ArBodyHandlerFunction;

class AsyncCallbackWebHandler {
 public:
  virtual ~AsyncCallbackWebHandler();
};

class AsyncWebServer {
 public:
  AsyncWebServer(uint16_t port);
  ~AsyncWebServer();
  void begin();
  void end();
  AsyncCallbackWebHandler& on(const char* uri, WebRequestMethodComposite method,
                              ArRequestHandlerFunction onRequest, ArUploadHandlerFunction onUpload = nullptr,
                              ArBodyHandlerFunction onBody = nullptr);
  void onNotFound(ArRequestHandlerFunction fn);
};
