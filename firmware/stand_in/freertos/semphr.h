// Stand-in: FreeRTOS mutexes (macros over the queue API in the real header).
#pragma once

#include "freertos/queue.h"

typedef QueueHandle_t SemaphoreHandle_t;

extern "C" SemaphoreHandle_t xSemaphoreCreateMutex(void);
extern "C" BaseType_t xSemaphoreTake(SemaphoreHandle_t xSemaphore, TickType_t xBlockTime);
extern "C" BaseType_t xSemaphoreGive(SemaphoreHandle_t xSemaphore);
