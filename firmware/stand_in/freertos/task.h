// Stand-in: FreeRTOS tasks (ESP-IDF adds xTaskCreatePinnedToCore).
#pragma once

#include "freertos/FreeRTOS.h"

typedef void* TaskHandle_t;
typedef void (*TaskFunction_t)(void*);

extern "C" BaseType_t xTaskCreatePinnedToCore(TaskFunction_t pvTaskCode, const char* pcName,
                                              uint32_t usStackDepth, void* pvParameters,
                                              UBaseType_t uxPriority, TaskHandle_t* pvCreatedTask,
                                              BaseType_t xCoreID);
extern "C" void vTaskDelay(TickType_t xTicksToDelay);
extern "C" void vTaskDelete(TaskHandle_t xTaskToDelete);
