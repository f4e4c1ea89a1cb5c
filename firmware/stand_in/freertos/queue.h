// Stand-in: FreeRTOS queues. In the real header most of these are macros over the xQueueGeneric*
// functions; the call forms below are the ones user code writes.
#pragma once

#include "freertos/FreeRTOS.h"

typedef void* QueueHandle_t;

extern "C" QueueHandle_t xQueueCreate(UBaseType_t uxQueueLength, UBaseType_t uxItemSize);
extern "C" BaseType_t xQueueSend(QueueHandle_t xQueue, const void* pvItemToQueue, TickType_t xTicksToWait);
extern "C" BaseType_t xQueueReceive(QueueHandle_t xQueue, void* pvBuffer, TickType_t xTicksToWait);
extern "C" BaseType_t xQueueReset(QueueHandle_t xQueue);
extern "C" UBaseType_t uxQueueMessagesWaiting(QueueHandle_t xQueue);
extern "C" void vQueueDelete(QueueHandle_t xQueue);
