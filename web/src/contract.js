// generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)
// The contract's constants for the dashboard (ES module; the station serves the same table).

export const PROTOCOL_VERSION = 1;
export const REPLIES = Object.freeze({
  "float_idle": "FLOAT_IDLE",
  "float_idle_w_data": "FLOAT_IDLE_W_DATA",
  "stop_data": "STOP_DATA",
  "data_total": "DATA_TOTAL",
  "err_prefix": "ERR ",
  "log_prefix": "# ",
  "ack_is_data": "DATA_OR_STOP_DATA",
  "ack_is_live_packet": "JSON_LIVE_PACKET",
  "status_request": "STATUS",
  "max_line_len": 95
});
export const STATUS = Object.freeze({
  "format": "<STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>",
  "states": {
    "UNKNOWN": -1,
    "CONNECTED": 0,
    "CONNECTED_W_DATA": 1,
    "EXECUTING_CMD": 2,
    "STATUS_ERROR": null
  },
  "auto_mode_states": [
    "AUTO_MODE_YES",
    "AUTO_MODE_NO"
  ],
  "conn_states": [
    "CONN_OK",
    "CONN_LOST"
  ],
  "hil_suffix": " | HIL"
});
export const COMMANDS = Object.freeze([
  {
    "name": "GO",
    "number": 1,
    "ack": "GO_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "mission",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [],
    "effect": "Run the two MATE vertical profiles (pre-descent packet first)",
    "group": "Mission",
    "confirm": "Start the mission now: the float dives and flies both profiles on its own"
  },
  {
    "name": "LISTENING",
    "number": 2,
    "reply": "data",
    "runs": "job",
    "job": "replay",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Replay the flash log as JSON data packets, then STOP_DATA",
    "group": "Mission",
    "ack": "DATA_OR_STOP_DATA",
    "confirm": ""
  },
  {
    "name": "BALANCE",
    "number": 3,
    "ack": "CMD3_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "balance",
    "motion": true,
    "precondition": "homed",
    "params": [],
    "effect": "Purge air: cycle the syringe until the float sinks (needs homing)",
    "group": "Bench",
    "confirm": "Cycle the syringe until the float sinks: it must be homed and in the water"
  },
  {
    "name": "CLEAR_SD",
    "number": 4,
    "ack": "CMD4_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Clear the flash CSV log and the legacy buffer",
    "group": "Maintenance",
    "confirm": "Erase the float's flash mission log: records not yet downloaded are lost",
    "job": ""
  },
  {
    "name": "SWITCH_AUTO_MODE",
    "number": 5,
    "ack": "SWITCH_AM_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Toggle Auto Mode",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "SEND_PACKAGE",
    "number": 6,
    "reply": "live_packet",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Send one live JSON snapshot",
    "group": "Mission",
    "ack": "JSON_LIVE_PACKET",
    "confirm": "",
    "job": ""
  },
  {
    "name": "TRY_UPLOAD",
    "number": 7,
    "ack": "TRY_UPLOAD_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "ota",
    "motion": false,
    "precondition": "ota_portal",
    "params": [],
    "effect": "Open the 5-minute OTA access point, then restore ESP-NOW",
    "group": "Maintenance",
    "confirm": "Open the OTA access point for 5 minutes: ESP-NOW is off meanwhile, so no command (not even STOP) reaches the float"
  },
  {
    "name": "PARAMS",
    "number": 8,
    "ack": "CHNG_PARMS_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "kp",
        "type": "f32",
        "slot": 0,
        "min": 0.0,
        "max": 100.0,
        "unit": "1/m",
        "choices": []
      },
      {
        "name": "ki",
        "type": "f32",
        "slot": 1,
        "min": 0.0,
        "max": 100.0,
        "unit": "1/(m*s)",
        "choices": []
      },
      {
        "name": "kd",
        "type": "f32",
        "slot": 2,
        "min": 0.0,
        "max": 100.0,
        "unit": "s/m",
        "choices": []
      }
    ],
    "effect": "Set the PID gains (travel fraction per metre)",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "TEST_FREQ",
    "number": 9,
    "ack": "TEST_FREQ_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "freq",
        "type": "u16",
        "slot": 0,
        "min": 0.0,
        "max": 65535.0,
        "unit": "steps/s",
        "choices": []
      }
    ],
    "effect": "Set the test-move speed, clamped to 10..1200 steps/s",
    "group": "Bench",
    "confirm": "",
    "job": ""
  },
  {
    "name": "TEST_STEPS",
    "number": 10,
    "ack": "TEST_STEPS_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "test_steps",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [
      {
        "name": "n",
        "type": "i32",
        "slot": 0,
        "min": -2147483648.0,
        "max": 2147483647.0,
        "unit": "steps",
        "choices": []
      }
    ],
    "effect": "Move the motor by n relative steps at the test speed",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "DEBUG",
    "number": 11,
    "ack": "DEBUG_MODE_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Toggle debug forwarding",
    "group": "Maintenance",
    "confirm": "",
    "job": ""
  },
  {
    "name": "HOME_MOTOR",
    "number": 12,
    "ack": "HOME_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "homing",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Run TOF homing",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "STOP",
    "number": 13,
    "ack": "STOP_RECVD",
    "reply": "ack",
    "runs": "stop",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Emergency stop: motor stopped, outputs off, back to idle",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "PARAMS_EXT",
    "number": 14,
    "ack": "CHNG_PID_EXT_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "period_ms",
        "type": "f32",
        "slot": 0,
        "min": 20.0,
        "max": 500.0,
        "unit": "ms",
        "choices": []
      },
      {
        "name": "alpha_d",
        "type": "f32",
        "slot": 1,
        "min": 0.05,
        "max": 1.0,
        "unit": "",
        "choices": []
      }
    ],
    "effect": "Set the PID tick period and derivative filter coefficient",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "SYRINGE_SET",
    "number": 15,
    "ack": "SYRINGE_SET_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "syringe_set",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [
      {
        "name": "u",
        "type": "f32",
        "slot": 0,
        "min": 0.0,
        "max": 1.0,
        "unit": "",
        "choices": []
      },
      {
        "name": "dur_s",
        "type": "f32",
        "slot": 1,
        "min": 0.5,
        "max": 300.0,
        "unit": "s",
        "choices": []
      }
    ],
    "effect": "Bench: drive the syringe to u for dur_s seconds, logging depth (no PID)",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "PID_HOLD",
    "number": 16,
    "ack": "PID_HOLD_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "pid_hold",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [
      {
        "name": "depth_m",
        "type": "f32",
        "slot": 0,
        "min": 0.1,
        "max": 5.0,
        "unit": "m",
        "choices": []
      },
      {
        "name": "dur_s",
        "type": "f32",
        "slot": 1,
        "min": 1.0,
        "max": 600.0,
        "unit": "s",
        "choices": []
      }
    ],
    "effect": "Bench: hold depth_m (bottom reference) for dur_s seconds with the PID, logging at 5 Hz",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "PID_STEP",
    "number": 17,
    "ack": "PID_STEP_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "pid_step",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [
      {
        "name": "depth_m",
        "type": "f32",
        "slot": 0,
        "min": 0.1,
        "max": 5.0,
        "unit": "m",
        "choices": []
      }
    ],
    "effect": "Bench: PID step response to depth_m for up to 60 s, logging at 10 Hz",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "SURFACE_OFFSET",
    "number": 18,
    "ack": "SURFACE_OFF_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "m",
        "type": "f32",
        "slot": 0,
        "min": 0.0,
        "max": 1.0,
        "unit": "m",
        "choices": []
      }
    ],
    "effect": "Set how far below the waterline the top of the float rests when floating",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "PROFILE_SET",
    "number": 19,
    "ack": "PROFILE_SET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "valid_profile",
    "params": [
      {
        "name": "count",
        "type": "i32",
        "slot": 0,
        "min": 1.0,
        "max": 10.0,
        "unit": "",
        "choices": []
      },
      {
        "name": "deep_bottom_m",
        "type": "f32",
        "slot": 1,
        "min": 0.3,
        "max": 5.0,
        "unit": "m",
        "choices": []
      },
      {
        "name": "shallow_top_m",
        "type": "f32",
        "slot": 2,
        "min": 0.0,
        "max": 3.0,
        "unit": "m",
        "choices": []
      },
      {
        "name": "tolerance_m",
        "type": "f32",
        "slot": 3,
        "min": 0.005,
        "max": 1.0,
        "unit": "m",
        "choices": []
      },
      {
        "name": "hold_s",
        "type": "f32",
        "slot": 4,
        "min": 1.0,
        "max": 600.0,
        "unit": "s",
        "choices": []
      },
      {
        "name": "descent_timeout_s",
        "type": "f32",
        "slot": 5,
        "min": 5.0,
        "max": 900.0,
        "unit": "s",
        "choices": []
      },
      {
        "name": "ascent_timeout_s",
        "type": "f32",
        "slot": 6,
        "min": 5.0,
        "max": 900.0,
        "unit": "s",
        "choices": []
      }
    ],
    "effect": "Set the mission profile (persisted); the shallow band must lie above the deep band",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "PROFILE_GET",
    "number": 20,
    "ack": "PROFILE_GET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Send the mission profile, company number and surface offset as one JSON packet",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "TIME_SYNC",
    "number": 21,
    "ack": "TIME_SYNC_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "unix_ms",
        "type": "u64",
        "slot": 0,
        "min": 1577836800000.0,
        "max": 4102444800000.0,
        "unit": "ms",
        "choices": []
      }
    ],
    "effect": "Set the float's UTC clock (packets then carry UTC)",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "COMPANY_SET",
    "number": 22,
    "ack": "COMPANY_SET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "company",
        "type": "text",
        "slot": 0,
        "min": 1.0,
        "max": 15.0,
        "unit": "",
        "choices": []
      }
    ],
    "effect": "Set the MATE company number carried in every packet (persisted)",
    "group": "Mission",
    "confirm": "",
    "job": ""
  },
  {
    "name": "CONTROLLER_SET",
    "number": 23,
    "ack": "CONTROLLER_SET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "controller_name",
    "params": [
      {
        "name": "name",
        "type": "text",
        "slot": 0,
        "min": 1.0,
        "max": 15.0,
        "choices": [
          "cascade",
          "pid"
        ],
        "unit": ""
      }
    ],
    "effect": "Choose the depth controller for GO and the bench commands: cascade (default) or pid (the seed's) (persisted)",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "LISTENING_FROM",
    "number": 24,
    "reply": "data",
    "runs": "job",
    "job": "replay",
    "motion": false,
    "precondition": "none",
    "params": [
      {
        "name": "from_seq",
        "type": "i32",
        "slot": 0,
        "min": 1.0,
        "max": 2147483647.0,
        "unit": "",
        "choices": []
      }
    ],
    "effect": "Resume a download: replay the flash log's records with seq >= from_seq, then STOP_DATA",
    "group": "Mission",
    "ack": "DATA_OR_STOP_DATA",
    "confirm": ""
  },
  {
    "name": "CASCADE_SET",
    "number": 25,
    "ack": "CASCADE_SET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "cascade_param",
    "params": [
      {
        "name": "name",
        "type": "text",
        "slot": 0,
        "min": 1.0,
        "max": 15.0,
        "unit": "",
        "choices": []
      },
      {
        "name": "value",
        "type": "f32",
        "slot": 4,
        "min": -1000000.0,
        "max": 1000000.0,
        "unit": "",
        "choices": []
      }
    ],
    "effect": "Set one cascade-controller parameter by name; the float checks it against that parameter's own range (RAM until reboot; CASCADE_GET lists names and ranges)",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "CASCADE_GET",
    "number": 26,
    "ack": "CASCADE_GET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Send every cascade-controller parameter with its value and valid range as JSON packets",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  }
]);
/** MATE Task 4.1 rules (the station's verdict.rules carry the same names). */
export const MATE = Object.freeze({
  "profiles": 2,
  "deep_target_bottom_m": 2.5,
  "shallow_target_top_m": 0.4,
  "tolerance_m": 0.33,
  "hold_s": 30,
  "packet_period_s": 5,
  "hold_packets": 7,
  "min_packets": 20,
  "period_slack_s": 0.6,
  "company_number": "EX01"
});
export const PHASES = Object.freeze({
  "idle": "idle",
  "descent": "descending",
  "deep_hold": "hold_deep",
  "ascent": "ascending",
  "shallow_hold": "hold_shallow",
  "surface_wait": "surface_wait",
  "done": "done",
  "aborted": "aborted"
});
export const LEGACY_PHASES = Object.freeze({
  "hold_2_5m": "hold_deep",
  "hold_40cm": "hold_shallow"
});
/** The spec's CSV columns, in order. */
export const SPEC_COLUMNS = Object.freeze([
  "company_number",
  "profile_id",
  "time_s",
  "pressure_kpa",
  "depth_m",
  "phase",
  "sensor_depth_m"
]);
export const FLASH_COLUMNS = Object.freeze([
  "company_number",
  "profile_id",
  "time_s",
  "pressure_kpa",
  "depth_m",
  "phase",
  "sensor_depth_m",
  "seq",
  "syringe_u",
  "mission",
  "kind",
  "depth_top_m",
  "depth_bottom_m",
  "utc_ms",
  "hil",
  "crc"
]);
