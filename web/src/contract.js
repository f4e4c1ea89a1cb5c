// generated — edit contract/float_contract.json, then `make contract` (tools/contract/gen.py)
// The contract's constants for the dashboard (ES module; the station serves the same table).

export const PROTOCOL_VERSION = 1;
/** The contract's fingerprint: the station compares the float's and the bridge's with its own. */
export const CONTRACT_HASH = "2326af0e";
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
/** ERR lines: `ERR <result> <subject> <detail>`; what each result means. */
export const ERROR_RESULTS = Object.freeze({
  "bad_line": "the line could not be read (unknown command, parameter count or syntax, line too long): nothing was sent",
  "bridge_busy": "ESPB's queue was full: the line was dropped and nothing was sent",
  "not_delivered": "ESPB's radio retries ran out: the float did not receive it",
  "refused": "the float refused it: a parameter outside its range, a precondition, a job already running"
});
export const ERROR_NO_SUBJECT = "-";
/** Machine signals: `SIG <type> key=value ...`, each type's fields (the station parses them). */
export const SIGNALS = Object.freeze({
  "prefix": "SIG ",
  "max_len": 199,
  "value_len": 32,
  "types": {
    "busy": {
      "doc": "ESPA ignored command cmd: it runs one at a time; job is what it is busy with",
      "fields": [
        {
          "name": "command",
          "key": "cmd",
          "kind": "command"
        },
        {
          "name": "state",
          "kind": "choice",
          "choices": [
            "booting",
            "awaiting_ack",
            "executing"
          ],
          "enum": "BusyState"
        },
        {
          "name": "job",
          "kind": "token",
          "optional": true
        }
      ]
    },
    "not_committed": {
      "doc": "command cmd (frame seq) was not run although its ACK may have been printed",
      "fields": [
        {
          "name": "command",
          "key": "cmd",
          "kind": "command"
        },
        {
          "name": "seq",
          "kind": "integer",
          "min": 0,
          "max": 65535
        },
        {
          "name": "why",
          "kind": "choice",
          "choices": [
            "ack_undelivered",
            "no_delivery_report",
            "superseded"
          ],
          "enum": "NotCommittedWhy"
        }
      ]
    },
    "safe_action": {
      "doc": "ESPA moved the syringe (or could not) on its own to keep the float safe",
      "fields": [
        {
          "name": "action",
          "kind": "choice",
          "choices": [
            "slow_sink",
            "park",
            "surface",
            "motion_blocked"
          ],
          "enum": "SafeAction"
        },
        {
          "name": "cause",
          "kind": "token"
        },
        {
          "name": "u",
          "kind": "number",
          "min": 0.0,
          "max": 1.0,
          "optional": true
        },
        {
          "name": "moved",
          "kind": "flag"
        }
      ]
    },
    "bench_begin": {
      "doc": "a bench test began (SYRINGE_SET, PID_HOLD, PID_STEP)",
      "fields": [
        {
          "name": "test",
          "kind": "choice",
          "choices": [
            "SYRINGE_SET",
            "PID_HOLD",
            "PID_STEP"
          ]
        },
        {
          "name": "dur_s",
          "kind": "number",
          "min": 0.0,
          "max": 86400.0
        },
        {
          "name": "u",
          "kind": "number",
          "min": 0.0,
          "max": 1.0,
          "optional": true
        },
        {
          "name": "target_m",
          "kind": "number",
          "min": -100.0,
          "max": 1000.0,
          "optional": true
        },
        {
          "name": "controller",
          "kind": "token",
          "optional": true
        }
      ]
    },
    "bench_sample": {
      "doc": "one bench sample every 100 or 200 ms (the target is bench_begin's)",
      "fields": [
        {
          "name": "t_ms",
          "kind": "integer",
          "min": 0,
          "max": 4294967295
        },
        {
          "name": "depth_m",
          "kind": "number",
          "min": -100.0,
          "max": 1000.0,
          "optional": true
        },
        {
          "name": "u",
          "kind": "number",
          "min": 0.0,
          "max": 1.0,
          "optional": true
        },
        {
          "name": "motor_pos",
          "kind": "integer",
          "min": -2147483648,
          "max": 2147483647
        }
      ]
    },
    "bench_end": {
      "doc": "a bench test ended",
      "fields": [
        {
          "name": "test",
          "kind": "choice",
          "choices": [
            "SYRINGE_SET",
            "PID_HOLD",
            "PID_STEP"
          ]
        },
        {
          "name": "result",
          "kind": "choice",
          "choices": [
            "done",
            "aborted"
          ]
        },
        {
          "name": "cause",
          "kind": "choice",
          "choices": [
            "stop",
            "tof_guard"
          ],
          "optional": true
        }
      ]
    },
    "power_begin": {
      "doc": "POWER_TEST began: waiting wait_s, then the syringe over stroke_u and back at speed_hz, from and back to u",
      "fields": [
        {
          "name": "wait_s",
          "kind": "number",
          "min": 0.0,
          "max": 3600.0
        },
        {
          "name": "stroke_u",
          "kind": "number",
          "min": 0.0,
          "max": 1.0
        },
        {
          "name": "speed_hz",
          "kind": "integer",
          "min": 0,
          "max": 100000
        },
        {
          "name": "u",
          "kind": "number",
          "min": 0.0,
          "max": 1.0
        }
      ]
    },
    "power": {
      "doc": "one POWER_TEST mode's figures (DOC-004) from n INA219 samples over dur_s",
      "fields": [
        {
          "name": "mode",
          "kind": "choice",
          "choices": [
            "waiting",
            "filling",
            "emptying"
          ],
          "enum": "PowerMode"
        },
        {
          "name": "mean_ma",
          "kind": "number",
          "min": -10000.0,
          "max": 10000.0
        },
        {
          "name": "peak_ma",
          "kind": "number",
          "min": -10000.0,
          "max": 10000.0
        },
        {
          "name": "mean_mv",
          "kind": "integer",
          "min": 0,
          "max": 65535
        },
        {
          "name": "min_mv",
          "kind": "integer",
          "min": 0,
          "max": 65535
        },
        {
          "name": "n",
          "kind": "integer",
          "min": 1,
          "max": 4294967295
        },
        {
          "name": "dur_s",
          "kind": "number",
          "min": 0.0,
          "max": 3600.0
        }
      ]
    },
    "power_end": {
      "doc": "POWER_TEST ended",
      "fields": [
        {
          "name": "result",
          "kind": "choice",
          "choices": [
            "done",
            "aborted"
          ]
        },
        {
          "name": "cause",
          "kind": "choice",
          "choices": [
            "stop",
            "tof_guard",
            "timeout",
            "no_reading"
          ],
          "optional": true
        }
      ]
    },
    "job": {
      "doc": "a job ESPA runs on its own (the boot homing) or for a command: begin, running every second, end",
      "fields": [
        {
          "name": "job",
          "kind": "token"
        },
        {
          "name": "phase",
          "kind": "choice",
          "choices": [
            "begin",
            "running",
            "end"
          ]
        },
        {
          "name": "cause",
          "kind": "choice",
          "choices": [
            "boot",
            "command"
          ],
          "optional": true,
          "enum": "JobCause"
        },
        {
          "name": "elapsed_s",
          "kind": "number",
          "min": 0.0,
          "max": 86400.0,
          "optional": true
        },
        {
          "name": "expect_s",
          "kind": "number",
          "min": 0.0,
          "max": 3600.0,
          "optional": true
        },
        {
          "name": "result",
          "kind": "choice",
          "choices": [
            "done",
            "failed",
            "aborted"
          ],
          "optional": true,
          "enum": "JobResult"
        }
      ]
    }
  }
});
/** The flash log's record kinds (what each is) and the ones LISTENING replays. */
export const RECORD_KINDS = Object.freeze({
  "pre_descent": "the packet at GO, at the surface before the first descent",
  "judge": "a 5-s judge packet: what MATE scores",
  "sample": "a 1-Hz sample between judge packets (the fit's data; LOG_FETCH only)",
  "event": "a phase change or a fault noted in the log"
});
export const REPLAYED_KINDS = Object.freeze([
  "pre_descent",
  "judge",
  "event"
]);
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
  "hil_suffix": " | HIL",
  "cfg_suffix": " | CFG ",
  "current_suffix": " | CURRENT: ",
  "contract_suffix": " | CONTRACT "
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
    "effect": "Set how far below the waterline the top of the float rests when floating (persisted)",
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
    "effect": "Set one cascade-controller parameter by name; the float checks it against that parameter's own range (persisted in the float profile; CASCADE_TRY for a RAM-only try; CASCADE_GET lists names and ranges)",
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
  },
  {
    "name": "CONFIG_GET",
    "number": 27,
    "ack": "CONFIG_GET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Send the whole float profile as JSON packets, then its version, field count, hash and source",
    "group": "Maintenance",
    "confirm": "",
    "job": ""
  },
  {
    "name": "CONFIG_SET",
    "number": 28,
    "ack": "CONFIG_SET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "profile_field",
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
    "effect": "Set one numeric float-profile field by name (not PROFILE_SET's), checked against its own range (persisted)",
    "group": "Maintenance",
    "confirm": "",
    "job": ""
  },
  {
    "name": "CONFIG_RESET",
    "number": 29,
    "ack": "CONFIG_RESET_RECVD",
    "reply": "ack",
    "runs": "instant",
    "motion": false,
    "precondition": "none",
    "params": [],
    "effect": "Factory reset: every float-profile field back to its default (persisted)",
    "group": "Maintenance",
    "confirm": "Reset the float profile to the factory defaults: the float forgets its geometry, water, mission profile and controller settings",
    "job": ""
  },
  {
    "name": "CASCADE_TRY",
    "number": 30,
    "ack": "CASCADE_TRY_RECVD",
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
    "effect": "Try one cascade-controller parameter in RAM only (lost at reboot; the profile hash then differs from the stored one)",
    "group": "Tuning",
    "confirm": "",
    "job": ""
  },
  {
    "name": "POWER_TEST",
    "number": 31,
    "ack": "POWER_TEST_RECVD",
    "reply": "ack",
    "runs": "job",
    "job": "power_test",
    "motion": true,
    "precondition": "motion_allowed",
    "params": [
      {
        "name": "wait_s",
        "type": "f32",
        "slot": 0,
        "min": 2.0,
        "max": 60.0,
        "unit": "s",
        "choices": []
      },
      {
        "name": "stroke_u",
        "type": "f32",
        "slot": 1,
        "min": 0.1,
        "max": 0.9,
        "unit": "",
        "choices": []
      }
    ],
    "effect": "Bench (DOC-004 power figures): measure the current while waiting for wait_s, then while the syringe fills and empties over stroke_u at the mission speed (back where it started); reports SIG power lines",
    "group": "Bench",
    "confirm": ""
  },
  {
    "name": "LOG_FETCH",
    "number": 32,
    "reply": "data",
    "runs": "job",
    "job": "log_fetch",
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
    "effect": "Send the whole flash log from record seq from_seq on, the 1-Hz samples included (what the fit needs), as JSON data packets after DATA_TOTAL, then STOP_DATA; resumable by seq; the log's downloaded mark is left to LISTENING",
    "group": "Mission",
    "ack": "DATA_OR_STOP_DATA",
    "confirm": ""
  }
]);
/** MATE Task 4.1 rules (the station's verdict.rules carry the same names). */
export const MATE = Object.freeze({
  "profiles": 2,
  "deep_target_bottom_m": 2.5,
  "shallow_target_top_m": 0.4,
  "tolerance_m": 0.33,
  "deep_band_as_written_lo_m": 2.27,
  "deep_band_as_written_hi_m": 2.83,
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
  "current_ma",
  "crc"
]);
/** The spreadsheet export's columns (name, unit, what): one depth reference per column. */
export const SHEET_COLUMNS = Object.freeze([
  {
    "name": "utc",
    "unit": "ISO 8601, UTC",
    "what": "the record's UTC (the float's clock, set by TIME_SYNC, to the ms); empty when the float's clock was never set"
  },
  {
    "name": "time_s",
    "unit": "s",
    "what": "mission time since the pre-descent packet: the X axis of the judges' graph"
  },
  {
    "name": "company_number",
    "unit": "",
    "what": "the company number the float sent"
  },
  {
    "name": "profile_id",
    "unit": "",
    "what": "0: the pre-descent packet; 1, 2: the profiles"
  },
  {
    "name": "phase",
    "unit": "",
    "what": "the float's mission phase (hold_deep, hold_shallow, ...)"
  },
  {
    "name": "kind",
    "unit": "",
    "what": "judge: a 5-s packet the MATE verdict counts; else the float's row kind (pre_descent, event, ...)"
  },
  {
    "name": "pressure_kpa",
    "unit": "kPa",
    "what": "absolute pressure at the Bar02 port"
  },
  {
    "name": "depth_top_m",
    "unit": "m",
    "what": "depth of the float's top in every row (the shallow hold is judged on it)"
  },
  {
    "name": "depth_bottom_m",
    "unit": "m",
    "what": "depth of the float's bottom in every row (the deep hold is judged on it)"
  },
  {
    "name": "depth_m",
    "unit": "m",
    "what": "the depth the float's packet states, as the judge reads it in the MATE line; its end is depth_m_ref"
  },
  {
    "name": "depth_m_ref",
    "unit": "",
    "what": "top or bottom: the end of the float depth_m measures in this row"
  },
  {
    "name": "sensor_depth_m",
    "unit": "m",
    "what": "the Bar02 port's own depth"
  },
  {
    "name": "hold",
    "unit": "",
    "what": "deep or shallow: the row is one of the seven packets of that hold the station points out"
  },
  {
    "name": "hold_packet",
    "unit": "",
    "what": "1 to 7: the packet's place among the hold's seven"
  },
  {
    "name": "seq",
    "unit": "",
    "what": "the record's order in the download (the verdict's evidence seq)"
  }
]);
/** The float profile: every field ESPA persists, in its hash's order (docs/float-profile.md). */
export const FLOAT_PROFILE = Object.freeze({
  "version": 1,
  "groups": [
    "company",
    "geometry",
    "syringe",
    "stepper",
    "water",
    "mission",
    "controller",
    "surface"
  ],
  "fields": [
    {
      "name": "company",
      "type": "text",
      "min": 1,
      "max": 15,
      "default": "EX01",
      "group": "company",
      "set_by": "COMPANY_SET",
      "effect": "the MATE company number carried in every packet",
      "unit": "",
      "choices": [],
      "member": "company"
    },
    {
      "name": "count",
      "type": "i32",
      "min": 1,
      "max": 10,
      "default": 2,
      "group": "mission",
      "set_by": "PROFILE_SET.count",
      "effect": "profiles flown by GO",
      "unit": "",
      "choices": [],
      "member": "count"
    },
    {
      "name": "deep_bottom_m",
      "type": "f32",
      "unit": "m",
      "min": 0.3,
      "max": 5.0,
      "default": 2.5,
      "group": "mission",
      "set_by": "PROFILE_SET.deep_bottom_m",
      "effect": "deep hold target (bottom of the float)",
      "choices": [],
      "member": "deep_bottom_m"
    },
    {
      "name": "shallow_top_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 3.0,
      "default": 0.4,
      "group": "mission",
      "set_by": "PROFILE_SET.shallow_top_m",
      "effect": "shallow hold target (top of the float)",
      "choices": [],
      "member": "shallow_top_m"
    },
    {
      "name": "tolerance_m",
      "type": "f32",
      "unit": "m",
      "min": 0.005,
      "max": 1.0,
      "default": 0.33,
      "group": "mission",
      "set_by": "PROFILE_SET.tolerance_m",
      "effect": "half-width of each hold band",
      "choices": [],
      "member": "tolerance_m"
    },
    {
      "name": "hold_s",
      "type": "f32",
      "unit": "s",
      "min": 1.0,
      "max": 600.0,
      "default": 30.0,
      "group": "mission",
      "set_by": "PROFILE_SET.hold_s",
      "effect": "length of each hold",
      "choices": [],
      "member": "hold_s"
    },
    {
      "name": "descent_timeout_s",
      "type": "f32",
      "unit": "s",
      "min": 5.0,
      "max": 900.0,
      "default": 180.0,
      "group": "mission",
      "set_by": "PROFILE_SET.descent_timeout_s",
      "effect": "descent plus deep hold timeout",
      "choices": [],
      "member": "descent_timeout_s"
    },
    {
      "name": "ascent_timeout_s",
      "type": "f32",
      "unit": "s",
      "min": 5.0,
      "max": 900.0,
      "default": 120.0,
      "group": "mission",
      "set_by": "PROFILE_SET.ascent_timeout_s",
      "effect": "ascent plus shallow hold timeout",
      "choices": [],
      "member": "ascent_timeout_s"
    },
    {
      "name": "surface_offset_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 1.0,
      "default": 0.1,
      "group": "surface",
      "set_by": "SURFACE_OFFSET",
      "effect": "how far below the waterline the top rests while waiting for recovery",
      "choices": [],
      "member": "surface_offset_m"
    },
    {
      "name": "controller",
      "type": "text",
      "min": 1,
      "max": 15,
      "default": "cascade",
      "choices": [
        "cascade",
        "pid"
      ],
      "group": "controller",
      "set_by": "CONTROLLER_SET",
      "effect": "the depth controller GO and the bench commands fly",
      "unit": "",
      "member": "controller"
    },
    {
      "name": "float_length_m",
      "type": "f32",
      "unit": "m",
      "min": 0.3,
      "max": 1.2,
      "default": 0.6,
      "group": "geometry",
      "set_by": "CASCADE_SET",
      "effect": "hull length top to bottom: turns the port depth into the judged top and bottom depths",
      "choices": [],
      "member": "float_length_m"
    },
    {
      "name": "port_top_m",
      "type": "f32",
      "unit": "m",
      "min": -0.1,
      "max": 0.3,
      "default": 0.02,
      "group": "geometry",
      "set_by": "CASCADE_SET",
      "effect": "Bar02 port below the top of the float (negative: above it)",
      "choices": [],
      "member": "port_top_m"
    },
    {
      "name": "port_zero_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 0.5,
      "default": 0.018,
      "group": "geometry",
      "set_by": "CASCADE_SET",
      "effect": "depth of the port while the surface zero is taken at boot (0: out of the water)",
      "choices": [],
      "member": "port_zero_m"
    },
    {
      "name": "water_kg_m3",
      "type": "f32",
      "unit": "kg/m^3",
      "min": 980.0,
      "max": 1050.0,
      "default": 997.0,
      "group": "water",
      "set_by": "CASCADE_SET",
      "effect": "water density the depth is computed with (fresh 995-999, World Championship salt ~1025)",
      "choices": [],
      "member": "water_kg_m3"
    },
    {
      "name": "stroke_s",
      "type": "f32",
      "unit": "s",
      "min": 7.9,
      "max": 110.0,
      "default": 15.7,
      "group": "stepper",
      "set_by": "CASCADE_SET",
      "effect": "full syringe stroke time: the mission motor speed and the controller slew limit",
      "choices": [],
      "member": "stroke_s"
    },
    {
      "name": "accel_steps_s2",
      "type": "f32",
      "unit": "steps/s^2",
      "min": 500.0,
      "max": 50000.0,
      "default": 6000.0,
      "group": "stepper",
      "set_by": "CASCADE_SET",
      "effect": "stepper acceleration during the mission",
      "choices": [],
      "member": "accel_steps_s2"
    },
    {
      "name": "kb_mps2",
      "type": "f32",
      "unit": "m/s^2",
      "min": 0.005,
      "max": 1.0,
      "default": 0.07,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "acceleration of a full syringe stroke (rho g dV / (mass x 1.15)); the controller model",
      "choices": [],
      "member": "kb_mps2"
    },
    {
      "name": "drag_per_m",
      "type": "f32",
      "unit": "1/m",
      "min": 0.0,
      "max": 5.0,
      "default": 0.65,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "quadratic drag per metre (1/2 rho C_d A / (mass x 1.15)); the controller model",
      "choices": [],
      "member": "drag_per_m"
    },
    {
      "name": "depth_sigma_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0002,
      "max": 0.1,
      "default": 0.003,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: depth noise",
      "choices": [],
      "member": "depth_sigma_m"
    },
    {
      "name": "accel_sigma",
      "type": "f32",
      "min": 0.0001,
      "max": 1.0,
      "default": 0.001,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: unmodelled acceleration noise",
      "unit": "",
      "choices": [],
      "member": "accel_sigma"
    },
    {
      "name": "neutral_walk",
      "type": "f32",
      "min": 0.0,
      "max": 0.05,
      "default": 0.006,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: drift of the neutral point",
      "unit": "",
      "choices": [],
      "member": "neutral_walk"
    },
    {
      "name": "neutral_initial",
      "type": "f32",
      "min": 0.0,
      "max": 1.0,
      "default": 0.5,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: first guess of the neutral syringe position",
      "unit": "",
      "choices": [],
      "member": "neutral_initial"
    },
    {
      "name": "neutral_sigma",
      "type": "f32",
      "min": 0.001,
      "max": 1.0,
      "default": 0.3,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: uncertainty of that first guess",
      "member": "neutral_initial_sigma",
      "unit": "",
      "choices": []
    },
    {
      "name": "drag_sigma",
      "type": "f32",
      "min": 0.0,
      "max": 2.0,
      "default": 0.5,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: first-guess uncertainty of the drag factor",
      "member": "drag_factor_sigma",
      "unit": "",
      "choices": []
    },
    {
      "name": "drag_walk",
      "type": "f32",
      "min": 0.0,
      "max": 0.1,
      "default": 0.002,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: drift of the drag factor",
      "member": "drag_factor_walk",
      "unit": "",
      "choices": []
    },
    {
      "name": "freeze_top_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 2.0,
      "default": 0.3,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "estimator: neutral point frozen while the top is shallower than this",
      "choices": [],
      "member": "freeze_top_m"
    },
    {
      "name": "latency_s",
      "type": "f32",
      "unit": "s",
      "min": 0.0,
      "max": 1.0,
      "default": 0.1,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "state forecast before the guidance uses it",
      "choices": [],
      "member": "latency_s"
    },
    {
      "name": "v_max_mps",
      "type": "f32",
      "unit": "m/s",
      "min": 0.01,
      "max": 0.6,
      "default": 0.13,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "guidance: cruise speed",
      "choices": [],
      "member": "v_max_mps"
    },
    {
      "name": "lambda_per_s",
      "type": "f32",
      "unit": "1/s",
      "min": 0.01,
      "max": 2.0,
      "default": 0.25,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "guidance: braking rate (braking starts about v_max / lambda out)",
      "choices": [],
      "member": "lambda_per_s"
    },
    {
      "name": "kw_per_s",
      "type": "f32",
      "unit": "1/s",
      "min": 0.01,
      "max": 5.0,
      "default": 0.3,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "inner loop: velocity gain",
      "choices": [],
      "member": "kw_per_s"
    },
    {
      "name": "near_gain_per_s",
      "type": "f32",
      "unit": "1/s",
      "min": 0.0,
      "max": 2.0,
      "default": 0.1,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "guidance: extra gain near the target",
      "choices": [],
      "member": "near_gain_per_s"
    },
    {
      "name": "near_band_m",
      "type": "f32",
      "unit": "m",
      "min": 0.005,
      "max": 1.0,
      "default": 0.05,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "guidance: width of the near-target band",
      "choices": [],
      "member": "near_band_m"
    },
    {
      "name": "stroke_ref_s",
      "type": "f32",
      "unit": "s",
      "min": 2.0,
      "max": 120.0,
      "default": 15.7,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "gain scaling: reference stroke time",
      "choices": [],
      "member": "stroke_ref_s"
    },
    {
      "name": "kb_ref_mps2",
      "type": "f32",
      "unit": "m/s^2",
      "min": 0.005,
      "max": 1.0,
      "default": 0.07,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "gain scaling: reference full-stroke acceleration",
      "choices": [],
      "member": "kb_ref_mps2"
    },
    {
      "name": "jerk_scale_min",
      "type": "f32",
      "min": 0.1,
      "max": 1.0,
      "default": 0.4,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "gain scaling: lower limit",
      "unit": "",
      "choices": [],
      "member": "jerk_scale_min"
    },
    {
      "name": "jerk_scale_max",
      "type": "f32",
      "min": 1.0,
      "max": 2.0,
      "default": 1.15,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "gain scaling: upper limit",
      "unit": "",
      "choices": [],
      "member": "jerk_scale_max"
    },
    {
      "name": "u_min",
      "type": "f32",
      "min": 0.0,
      "max": 1.0,
      "default": 0.0,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "lowest syringe position the controller commands",
      "unit": "",
      "choices": [],
      "member": "u_min"
    },
    {
      "name": "u_max",
      "type": "f32",
      "min": 0.0,
      "max": 1.0,
      "default": 1.0,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "highest syringe position the controller commands",
      "unit": "",
      "choices": [],
      "member": "u_max"
    },
    {
      "name": "rise_offset_max",
      "type": "f32",
      "min": 0.05,
      "max": 1.0,
      "default": 0.3,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "inner loop: at most this much lighter than neutral",
      "unit": "",
      "choices": [],
      "member": "rise_offset_max"
    },
    {
      "name": "governor_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 1.0,
      "default": 0.1,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "governor margin to the ice supervisor trip level (0: off)",
      "member": "governor_margin_m",
      "choices": []
    },
    {
      "name": "failsafe_heavy",
      "type": "f32",
      "min": 0.005,
      "max": 0.5,
      "default": 0.05,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "fail-safe on invalid depth: this much heavier than neutral",
      "unit": "",
      "choices": [],
      "member": "failsafe_heavy"
    },
    {
      "name": "depth_timeout_s",
      "type": "f32",
      "unit": "s",
      "min": 0.05,
      "max": 10.0,
      "default": 0.5,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "depth older than this is invalid (fail-safe)",
      "choices": [],
      "member": "depth_timeout_s"
    },
    {
      "name": "supervisor_on",
      "type": "f32",
      "min": 0.0,
      "max": 1.0,
      "default": 1.0,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "ice-ceiling supervisor: 1 on, 0 off (bench comparisons only)",
      "member": "supervisor_enabled",
      "unit": "",
      "choices": []
    },
    {
      "name": "ice_top_m",
      "type": "f32",
      "unit": "m",
      "min": -1.0,
      "max": 3.0,
      "default": 0.0,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: depth of the ice ceiling (top of the float)",
      "choices": [],
      "member": "ice_top_m"
    },
    {
      "name": "ice_margin_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 1.0,
      "default": 0.15,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: trip margin below the ice",
      "choices": [],
      "member": "ice_margin_m"
    },
    {
      "name": "arm_top_m",
      "type": "f32",
      "unit": "m",
      "min": 0.0,
      "max": 3.0,
      "default": 0.25,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: armed while the top is deeper than this",
      "choices": [],
      "member": "arm_top_m"
    },
    {
      "name": "guard_authority",
      "type": "f32",
      "min": 0.1,
      "max": 2.0,
      "default": 0.8,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: share of the sink authority it counts on",
      "unit": "",
      "choices": [],
      "member": "guard_authority"
    },
    {
      "name": "guard_rise_auth",
      "type": "f32",
      "min": 0.5,
      "max": 5.0,
      "default": 1.2,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: factor on the rise authority it assumes",
      "member": "guard_rise_authority",
      "unit": "",
      "choices": []
    },
    {
      "name": "guard_drag",
      "type": "f32",
      "min": 0.0,
      "max": 2.0,
      "default": 0.5,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: share of the drag it counts on",
      "unit": "",
      "choices": [],
      "member": "guard_drag"
    },
    {
      "name": "guard_b_margin",
      "type": "f32",
      "min": 0.0,
      "max": 0.5,
      "default": 0.02,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: neutral-point margin",
      "member": "guard_neutral_margin",
      "unit": "",
      "choices": []
    },
    {
      "name": "guard_stroke",
      "type": "f32",
      "min": 0.5,
      "max": 5.0,
      "default": 1.1,
      "group": "controller",
      "set_by": "CASCADE_SET",
      "effect": "supervisor: factor on the stroke time",
      "member": "guard_stroke_factor",
      "unit": "",
      "choices": []
    },
    {
      "name": "hull_diameter_m",
      "type": "f32",
      "unit": "m",
      "min": 0.03,
      "max": 0.5,
      "default": 0.1,
      "group": "geometry",
      "set_by": "CONFIG_SET",
      "effect": "outer hull diameter (records, fit and judges; the controller does not use it)",
      "choices": [],
      "member": "hull_diameter_m"
    },
    {
      "name": "syringe_ml",
      "type": "f32",
      "unit": "mL",
      "min": 2.0,
      "max": 300.0,
      "default": 60.0,
      "group": "syringe",
      "set_by": "CONFIG_SET",
      "effect": "volume of one syringe (two are fitted; records, fit and judges)",
      "choices": [],
      "member": "syringe_ml"
    }
  ]
});
