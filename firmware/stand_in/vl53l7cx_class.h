// Stand-in: stm32duino/VL53L7CX 1.0.3 (vl53l7cx_class.h and the ULD's api header): the class and
// the result layout the range adapter reads. All ULD calls return a uint8_t status, 0 = OK.
#pragma once

#include "Arduino.h"
#include "Wire.h"

#define VL53L7CX_DEFAULT_I2C_ADDRESS ((uint16_t)0x52)
#define VL53L7CX_RESOLUTION_4X4 ((uint8_t)16U)
#define VL53L7CX_RESOLUTION_8X8 ((uint8_t)64U)
#define VL53L7CX_RANGING_MODE_CONTINUOUS ((uint8_t)1U)
#define VL53L7CX_RANGING_MODE_AUTONOMOUS ((uint8_t)3U)
#define VL53L7CX_STATUS_OK ((uint8_t)0U)
#define VL53L7CX_STATUS_INVALID_PARAM ((uint8_t)127U)
#define VL53L7CX_RESOLUTION_MAX 64
#ifndef VL53L7CX_NB_TARGET_PER_ZONE
#define VL53L7CX_NB_TARGET_PER_ZONE 1U
#endif

typedef struct {
  int8_t silicon_temp_degc;
  uint32_t ambient_per_spad[VL53L7CX_RESOLUTION_MAX];
  uint8_t nb_target_detected[VL53L7CX_RESOLUTION_MAX];
  uint32_t nb_spads_enabled[VL53L7CX_RESOLUTION_MAX];
  uint32_t signal_per_spad[VL53L7CX_RESOLUTION_MAX * VL53L7CX_NB_TARGET_PER_ZONE];
  uint16_t range_sigma_mm[VL53L7CX_RESOLUTION_MAX * VL53L7CX_NB_TARGET_PER_ZONE];
  int16_t distance_mm[VL53L7CX_RESOLUTION_MAX * VL53L7CX_NB_TARGET_PER_ZONE];
  uint8_t reflectance[VL53L7CX_RESOLUTION_MAX * VL53L7CX_NB_TARGET_PER_ZONE];
  uint8_t target_status[VL53L7CX_RESOLUTION_MAX * VL53L7CX_NB_TARGET_PER_ZONE];
  struct {
    float motion[32];
  } motion_indicator;
} VL53L7CX_ResultsData;

class VL53L7CX {
 public:
  VL53L7CX(TwoWire* i2c, int lpn_pin, int i2c_rst_pin = -1);
  virtual ~VL53L7CX();
  virtual int begin();
  virtual int end();
  int init_sensor(uint8_t addr = VL53L7CX_DEFAULT_I2C_ADDRESS);
  uint8_t vl53l7cx_is_alive(uint8_t* p_is_alive);
  uint8_t vl53l7cx_set_resolution(uint8_t resolution);
  uint8_t vl53l7cx_set_ranging_frequency_hz(uint8_t frequency_hz);
  uint8_t vl53l7cx_set_ranging_mode(uint8_t ranging_mode);
  uint8_t vl53l7cx_start_ranging();
  uint8_t vl53l7cx_stop_ranging();
  uint8_t vl53l7cx_check_data_ready(uint8_t* p_isReady);
  uint8_t vl53l7cx_get_ranging_data(VL53L7CX_ResultsData* p_results);
};
