// Central configuration: pins, mechanics, geometry, timing and network constants, each with its
// reason. Portable C++17: shared by the ESP32 builds, the host tests and float-sim (which reads the
// same geometry so judge depths are computed identically on both sides).
#pragma once

#include <cstdint>

#include "contract_gen.h"  // MATE rules (contract/float_contract.json)

namespace fs::config {

// ---- ESPA pins (seed pin table) ------------------------------------------------------------------
inline constexpr uint8_t PIN_MOTOR_DIR = 32;
inline constexpr uint8_t PIN_MOTOR_STEP = 33;
inline constexpr uint8_t PIN_MOTOR_EN = 27;     // DRV8825 enable, active LOW
inline constexpr uint8_t PIN_MOTOR_SLEEP = 25;  // held HIGH during operation
inline constexpr uint8_t PIN_MOTOR_RST = 26;    // held HIGH during operation
inline constexpr uint8_t PIN_I2C_SDA = 21;
inline constexpr uint8_t PIN_I2C_SCL = 22;
inline constexpr uint8_t PIN_TOF_LPN = 16;  // VL53L7CX LPn (XSHUT)
inline constexpr uint8_t PIN_TOF_INT = 15;  // unused in polling mode
inline constexpr uint8_t PIN_LED_R = 19;
inline constexpr uint8_t PIN_LED_G = 18;
inline constexpr uint8_t PIN_LED_B = 5;
// ---- ESPB pins ---------------------------------------------------------------------------------
inline constexpr uint8_t PIN_ESPB_LED = 2;
inline constexpr uint32_t SERIAL_BAUD = 115200;

// ---- I2C devices -----------------------------------------------------------------------------------
inline constexpr uint8_t I2C_ADDR_TOF = 0x29;
inline constexpr uint8_t I2C_ADDR_BAR02 = 0x76;
inline constexpr uint8_t I2C_ADDR_INA219 = 0x40;
inline constexpr uint32_t I2C_CLOCK_INIT_HZ = 100000;  // INA219 init
inline constexpr uint32_t I2C_CLOCK_TOF_HZ = 1000000;  // VL53L7CX raises the shared bus

// ---- Motor and lead screw --------------------------------------------------------------------------
inline constexpr int STEPS_PER_REV = 200;
inline constexpr double GEAR_RATIO = 26.85124;
inline constexpr double LEAD_MM = 8.0;                                        // 2 mm pitch x 4 starts
inline constexpr double STEPS_PER_MM = STEPS_PER_REV * GEAR_RATIO / LEAD_MM;  // 671.28
inline constexpr double TRAVEL_MM = 35.0;
inline constexpr int32_t MOTOR_MAX_STEPS = static_cast<int32_t>(TRAVEL_MM * STEPS_PER_MM);  // 23494
inline constexpr int32_t MOTOR_ENDSTOP_MARGIN = 10;
inline constexpr int32_t MOTOR_USABLE_STEPS = MOTOR_MAX_STEPS - 2 * MOTOR_ENDSTOP_MARGIN;
inline constexpr uint32_t MOTOR_MAX_SPEED_HZ = 1500;  // homing and the default mission speed
// The mission speed follows the cascade's configured stroke time (CASCADE_SET stroke_s: one fact for
// the motor and the controller's slew limit), within these limits (docs/physics.md §2.7: 940-2940).
inline constexpr uint32_t MOTOR_MISSION_SPEED_MIN_HZ = 200;
inline constexpr uint32_t MOTOR_MISSION_SPEED_MAX_HZ = 3000;
inline constexpr uint32_t MOTOR_ACCEL = 6000;
inline constexpr uint32_t MOTOR_HOMING_SPEED_HZ = 1500;
inline constexpr uint32_t TEST_FREQ_MIN = 10;
inline constexpr uint32_t TEST_FREQ_MAX = 1200;
// Set when the lead screw is mounted so that positive steps retract the piston.
inline constexpr bool MOTOR_INVERT_LOGICAL = false;

// u in [0,1]: 0 = syringes empty (floats), 1 = full (sinks). Callers never hard-code signs.
constexpr int32_t uToMotorPos(float u) {
  const float c = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
  const int32_t pos = MOTOR_ENDSTOP_MARGIN + static_cast<int32_t>(c * MOTOR_USABLE_STEPS + 0.5f);
  return MOTOR_INVERT_LOGICAL ? -pos : pos;
}
constexpr float motorPosToU(int32_t pos) {
  const int32_t p = MOTOR_INVERT_LOGICAL ? -pos : pos;
  const float u = static_cast<float>(p - MOTOR_ENDSTOP_MARGIN) / MOTOR_USABLE_STEPS;
  return u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
}

// ---- TOF homing and guard (seed) ---------------------------------------------------------------------
inline constexpr uint16_t TOF_HOMING_THRESHOLD = 75;    // phase 2 stops above this
inline constexpr uint16_t TOF_HOMING_APPROACH_MM = 50;  // phase 1 stops below this
inline constexpr uint16_t TOF_SAFE_RANGE_MIN_MM = 40;   // syringe fully extended
inline constexpr uint16_t TOF_SAFE_RANGE_MAX_MM = 85;   // beyond: risk of the back stop
inline constexpr uint16_t TOF_RAW_OFFSET_MM = 6;
inline constexpr uint16_t TOF_ZONE_MASK = 0x0660;
inline constexpr int TOF_CONFIRM_SAMPLES = 3;

// ---- Geometry (shared with float-sim) ---------------------------------------------------------------
inline constexpr double FLOAT_LENGTH_M = 0.60;         // top to bottom
inline constexpr double FLOAT_TOP_TO_SENSOR_M = 0.02;  // pressure port below the top
inline constexpr double SENSOR_TO_BOTTOM_M = FLOAT_LENGTH_M - FLOAT_TOP_TO_SENSOR_M;
inline constexpr double ANTENNA_ABOVE_TOP_M = 0.12;  // radio works while this is above water
inline constexpr double SURFACE_TARGET_OFFSET_M = 0.10;
// Where the Bar02 port is while the surface zero is averaged at boot: the float floats in the
// deployment hole with its top ~2 mm out of the water, so the port is already this far below the
// waterline. Without it every depth reads this much too shallow (a constant bias of ~1.8 cm).
// Runtime: CASCADE_SET port_zero_m (with float_length_m and port_top_m, the port below the top; the float's
// geometry as the team measured it).
inline constexpr double TOP_FREEBOARD_AT_ZERO_M = 0.002;
inline constexpr double PORT_DEPTH_AT_ZERO_M = FLOAT_TOP_TO_SENSOR_M - TOP_FREEBOARD_AT_ZERO_M;

// ---- Water and pressure --------------------------------------------------------------------------------
inline constexpr double WATER_DENSITY_FRESH = 997.0;
inline constexpr double GRAVITY = 9.80665;

// ---- Mission (MATE 2026 Task 4.1) ---------------------------------------------------------------------
#ifdef POOL_TEST_PROFILE
// A 70 cm test pool: with the 0.60 m hull the top can only move between the surface and ~10 cm, so
// the pool profile is a 6 cm step (the reference's 0.63/0.06 m targets assumed a 0.49 m float).
inline constexpr int PROFILE_COUNT = 1;
inline constexpr double DEEP_TARGET_BOTTOM_M = 0.68;
inline constexpr double SHALLOW_TARGET_TOP_M = 0.02;
inline constexpr double DEPTH_TOLERANCE_M = 0.02;
inline constexpr double HOLD_S = 8.0;
inline constexpr double DESCENT_TIMEOUT_S = 45.0;
inline constexpr double ASCENT_TIMEOUT_S = 45.0;
inline constexpr uint32_t JUDGE_PACKET_PERIOD_MS = 2000;
#else
// The rule book's numbers come from the contract; the timeouts are ours.
inline constexpr int PROFILE_COUNT = mate::kProfiles;
inline constexpr double DEEP_TARGET_BOTTOM_M = mate::kDeepTargetBottomM;
inline constexpr double SHALLOW_TARGET_TOP_M = mate::kShallowTargetTopM;
inline constexpr double DEPTH_TOLERANCE_M = mate::kToleranceM;
inline constexpr double HOLD_S = mate::kHoldS;
inline constexpr double DESCENT_TIMEOUT_S = 180.0;
inline constexpr double ASCENT_TIMEOUT_S = 120.0;
inline constexpr uint32_t JUDGE_PACKET_PERIOD_MS = mate::kPacketPeriodMs;
#endif
// The shallow band (top reference) must lie wholly above the deep band (bottom reference); PROFILE_SET
// enforces the same rule at runtime.
static_assert(SHALLOW_TARGET_TOP_M + FLOAT_LENGTH_M + DEPTH_TOLERANCE_M <
                  DEEP_TARGET_BOTTOM_M - DEPTH_TOLERANCE_M,
              "mission profile: the shallow band overlaps the deep band for this float length");
inline constexpr int MIN_JUDGE_PACKETS = mate::kMinPackets;
inline constexpr const char* COMPANY_NUMBER = mate::kCompanyNumber;

// ---- PID defaults (seed v10) -------------------------------------------------------------------------
inline constexpr float PID_KP = 0.17f;
inline constexpr float PID_KI = 0.0f;
inline constexpr float PID_KD = 0.13f;
inline constexpr float PID_ALPHA_D = 0.25f;
inline constexpr float PID_INTEGRAL_LIMIT = 5.0f;
inline constexpr float PID_U_NEUTRAL = 0.011f;
inline constexpr uint16_t PID_PERIOD_MS = 50;

// ---- Timing -----------------------------------------------------------------------------------------
inline constexpr uint32_t HEARTBEAT_PERIOD_MS = 500;       // idle FLOAT_IDLE / FLOAT_IDLE_W_DATA
inline constexpr uint32_t ACK_DELIVERY_TIMEOUT_MS = 1000;  // commit only if delivered by then
inline constexpr uint32_t ESPB_FORWARD_RETRY_MS = 100;     // ESPB's send retry window
inline constexpr uint32_t BATT_THRESH_MV = 12000;
inline constexpr const char* FLASH_LOG_PATH = "/mission/current_profile.csv";

// ---- ESP-NOW ----------------------------------------------------------------------------------------
inline constexpr uint8_t ESPNOW_CHANNEL = 1;
// Peers; override per team with -DMAC_ESPA_BYTES=... in a private build flag.
#ifndef MAC_ESPA_BYTES
#define MAC_ESPA_BYTES {0x88, 0x57, 0x21, 0x84, 0x83, 0x8C}
#endif
#ifndef MAC_ESPB_BYTES
#define MAC_ESPB_BYTES {0x88, 0x57, 0x21, 0x84, 0x8C, 0xE8}
#endif
inline constexpr uint8_t MAC_ESPA[6] = MAC_ESPA_BYTES;  // used by ESPB
inline constexpr uint8_t MAC_ESPB[6] = MAC_ESPB_BYTES;  // used by ESPA

}  // namespace fs::config
