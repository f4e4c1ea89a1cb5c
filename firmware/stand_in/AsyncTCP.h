// Stand-in: ESP32Async/AsyncTCP 3.x, only as far as ESPAsyncWebServer.h needs it.
#pragma once

#include "Arduino.h"

class AsyncClient;
