// Stand-in: the IDF WiFi calls the adapters use (same signatures in IDF 4.4 and 5.5).
#pragma once

#include <stdbool.h>

#include "esp_err.h"
#include "esp_wifi_types.h"

extern "C" {
esp_err_t esp_wifi_set_channel(uint8_t primary, wifi_second_chan_t second);
esp_err_t esp_wifi_set_promiscuous(bool en);
esp_err_t esp_wifi_set_promiscuous_rx_cb(wifi_promiscuous_cb_t cb);
esp_err_t esp_wifi_set_promiscuous_filter(const wifi_promiscuous_filter_t* filter);
}
