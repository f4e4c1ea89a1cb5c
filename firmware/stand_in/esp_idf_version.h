// Stand-in: IDF version macros (real header: components/esp_common/include/esp_idf_version.h).
#pragma once

#if !defined(FS_STANDIN_IDF_MAJOR) || !defined(FS_STANDIN_IDF_MINOR)
#error "stand-in build: define FS_STANDIN_IDF_MAJOR and FS_STANDIN_IDF_MINOR (4.4 or 5.5)"
#endif

#define ESP_IDF_VERSION_MAJOR FS_STANDIN_IDF_MAJOR
#define ESP_IDF_VERSION_MINOR FS_STANDIN_IDF_MINOR
#define ESP_IDF_VERSION_PATCH 0
#define ESP_IDF_VERSION_VAL(major, minor, patch) (((major) << 16) | ((minor) << 8) | (patch))
#define ESP_IDF_VERSION \
  ESP_IDF_VERSION_VAL(ESP_IDF_VERSION_MAJOR, ESP_IDF_VERSION_MINOR, ESP_IDF_VERSION_PATCH)
