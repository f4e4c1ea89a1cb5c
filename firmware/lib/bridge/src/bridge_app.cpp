// ESPB: USB serial lines <-> ESP-NOW frames, with a STATUS cache driven only by ESPA's frames.
//
// USB line grammar (both directions; every line ESPB prints ends with "\r\n"):
//
//   station -> ESPB   one command per line, ending "\n" or "\r" ("\r\n" is fine):
//     line    := ws* NAME (ws+ PARAM)* ws*        ws = space or tab; at most 95 characters
//     NAME    := a command of the table in float_common.h (exact, case-sensitive) | "STATUS"
//     PARAM   := f32 (finite decimal) | i32 | u16 | u64 (decimal integers in their type's range)
//              | text (1..15 of A-Z a-z 0-9 _ -), exactly as many as the table lists
//     empty lines are ignored.
//
//   ESPB -> station
//     <ACK>                     an acceptance ACK verbatim, e.g. GO_RECVD (once per command)
//     {...}                     a JSON packet verbatim (record replay, live, pre-descent, profile)
//     DATA_TOTAL <n> <bytes>    start of a LISTENING(_FROM) replay: n record packets follow, <bytes>
//                               long as printed here (line endings included)
//     STOP_DATA                 end of a LISTENING replay
//     FLOAT_IDLE | FLOAT_IDLE_W_DATA
//                               once each time the cached state changes to idle (completion);
//                               the 500 ms heartbeats themselves are not forwarded
//     <STATE> | <AM> | <CONN> | BATTERY: <mV> | RSSI: <dBm>[ | HIL][ | CFG <8 hex>][ | CURRENT: <mA>]
//     | CONTRACT <8 hex>[/<8 hex>]
//                               the answer to STATUS, after the command-0 probe's delivery result
//     ERR <result> <subject> <detail>
//                               an error (protocol/error_line.h): `bad_line` ESPB could not read
//                               the line (unknown command, parameter count or syntax, too long);
//                               `bridge_busy` its queue was full, the line dropped; `not_delivered`
//                               100 ms of radio retries ran out; ESPA's Error frames verbatim, e.g.
//                               `ERR refused SYRINGE_SET u=1.5 outside [0, 1]`. subject: the command
//                               (or STATUS) it is about, `-` for none
//     # <text>                  a log line (ESPA's log frames, ESPB's own notes); never a reply
//     SIG <type> key=value ...  a machine signal (protocol/signals.h): ESPA's signal frames verbatim
//                               when grammatical (else as a `# ` log line), and ESPB's own
//                               `SIG not_committed ...` when a heartbeat says the command whose ACK
//                               was printed did not commit (kFlagNotCommitted)
//   No line ESPB prints holds a control character: any in a frame's text is printed as '?'.
//
// Cached state: heartbeat -> 0 (CONNECTED) or 1 (CONNECTED_W_DATA) from its has-data flag; ACK or
// data -> 2 (EXECUTING_CMD); log frames -> 2 only when flagged executing; errors leave it. Auto mode
// and battery come from every frame's fields, RSSI from the radio (ESPA's frames only). CONN comes
// from the delivery result of the last frame ESPB sent (the STATUS probe or a command).
#include "bridge/bridge_app.h"

#include <cstdio>
#include <cstring>

#include "config.h"
#include "float_common.h"
#include "protocol/command_line.h"
#include "protocol/error_line.h"
#include "protocol/frames.h"
#include "protocol/line_assembler.h"
#include "protocol/safe_text.h"
#include "protocol/signals.h"
#include "protocol/status_line.h"

namespace fs::espb {
namespace {

constexpr int kQueueCap = 4;
constexpr uint32_t kBlinkHalfPeriodMs = 75;  // LED_ERROR: very fast blink

struct Outgoing {
  CommandFrame frame;
  bool probe;
  char name[24];
};

}  // namespace

struct BridgeApp::Impl {
  explicit Impl(const BridgeHardware& h) : hw(h) {}

  BridgeHardware hw;
  protocol::LineAssembler lines;
  protocol::BridgeStatus status;
  // Restarts at 1 on every reset (ESPB's hal has no entropy, and the time of the first line after a
  // reset is nearly the same every boot). That is safe because ESPA takes a frame for a retry only
  // when seq, command AND payload all match: a reused seq can only be mistaken for a byte-identical
  // request, and re-acknowledging that one while it runs is the right answer.
  uint16_t next_seq = 1;

  Outgoing queue[kQueueCap] = {};
  int queue_head = 0;
  int queue_count = 0;

  bool in_flight = false;
  Outgoing current = {};
  uint32_t first_send_ms = 0;
  bool attempt_queued = false;

  bool have_last_ack = false;
  uint16_t last_ack_seq = 0;
  // The last data frame printed. ESPA resends a frame whose delivery report it missed although the
  // frame arrived, on its next tick: the same send id and text again within 50 ms is that resend,
  // not new data. A record sent again by a new replay (LISTENING_FROM after a replug) has a new send
  // id and comes a station round trip later (a 1 s window dropped one in test_serial_replug).
  static constexpr uint32_t kDataResendWindowMs = 50;
  bool have_last_data = false;
  uint8_t last_data_id = 0;
  uint32_t last_data_ms = 0;
  char last_data[kReplyTextLen] = {};
  uint32_t now = 0;
  // The command whose ACK was printed and whose commit no heartbeat has confirmed yet.
  bool awaiting_commit = false;
  uint16_t awaiting_seq = 0;
  char awaiting_name[24] = {};
  uint16_t forwarded_seq = 0;  // the last command frame sent to the float, and its name
  char forwarded_name[24] = {};

  FloatLEDState led_state = LED_OFF;

  // Every line ends here: a control character inside (from ESPA's frame text or an echoed token)
  // is printed as '?', so one frame or one request can never forge a second line at the station.
  void writeText(const char* text) {
    const char* run = text;
    for (const char* p = text;; ++p) {
      if (*p != '\0' && !protocol::isControlChar(*p)) continue;
      hw.usb.write(run, static_cast<size_t>(p - run));
      if (*p == '\0') return;
      hw.usb.write("?", 1);
      run = p + 1;
    }
  }

  void printLine(const char* text) {
    writeText(text);
    hw.usb.write("\r\n", 2);
  }

  void printf2(const char* a, const char* b) {
    writeText(a);
    printLine(b);
  }

  static bool startsWithResult(const char* text, ErrResult result) {
    const char* name = errResultName(result);
    const size_t n = std::strlen(name);
    return std::strncmp(text, name, n) == 0 && text[n] == ' ';
  }

  void printError(ErrResult result, const char* subject, const char* detail) {
    char line[protocol::kErrorLen + 40];
    protocol::formatErrorLine(result, subject, detail, line, sizeof line);
    printLine(line);
  }

  // ESPA's Error frame verbatim after "ERR " when it is in the grammar and a result the float can give
  // (refused, bad_line: the bridge's own results are ESPB's to say); anything else is printed as a
  // refusal about no command, so a broken frame can never name (and fail) the wrong command.
  void printFloatError(const char* text) {
    char why[64];
    const bool floats =
        startsWithResult(text, ErrResult::Refused) || startsWithResult(text, ErrResult::BadLine);
    if (floats && protocol::checkErrorText(text, why, sizeof why)) {
      printf2(kErrPrefix, text);
    } else {
      printError(ErrResult::Refused, nullptr, text);
    }
  }

  // A signal frame's text verbatim when it is a whole signal line; anything else from the air is
  // only a log line, so a broken frame can never pass for a signal.
  void printSignal(const char* text) {
    char why[64];
    if (protocol::checkSignal(text, why, sizeof why)) {
      printLine(text);
    } else {
      printf2("# signal frame dropped as a signal: ", text);
    }
  }

  // STATUS probes go ahead of queued commands so the answer comes within one retry window.
  void enqueue(const Outgoing& out) {
    if (queue_count >= kQueueCap) {
      char msg[96];
      protocol::formatErrorLine(ErrResult::BridgeBusy, out.name, "bridge queue full, the line was dropped",
                                msg, sizeof msg);
      printLine(msg);
      return;
    }
    if (out.probe) {
      queue_head = (queue_head + kQueueCap - 1) % kQueueCap;
      queue[queue_head] = out;
    } else {
      queue[(queue_head + queue_count) % kQueueCap] = out;
    }
    ++queue_count;
  }

  void handleLine(const char* text, size_t len) {
    const protocol::ParsedLine parsed = protocol::parseCommandLine(text, len);
    switch (parsed.kind) {
      case protocol::LineKind::Empty:
        return;
      case protocol::LineKind::Error:
        printError(ErrResult::BadLine, parsed.subject, parsed.error);
        return;
      case protocol::LineKind::Status: {
        Outgoing out{};
        out.frame = protocol::makeProbe();
        out.probe = true;
        std::snprintf(out.name, sizeof out.name, "%s", protocol::kStatusCommand);
        enqueue(out);
        return;
      }
      case protocol::LineKind::Command: {
        Outgoing out{};
        out.frame = parsed.frame;
        out.frame.seq = next_seq;
        next_seq = static_cast<uint16_t>(next_seq + 1);
        if (next_seq == 0) next_seq = 1;  // 0 is the probe's
        out.probe = false;
        std::snprintf(out.name, sizeof out.name, "%s", parsed.spec->name);
        enqueue(out);
        return;
      }
    }
  }

  void readUsb() {
    char buf[64];
    for (;;) {
      const size_t n = hw.usb.read(buf, sizeof buf);
      if (n == 0) return;
      for (size_t i = 0; i < n; ++i) {
        if (lines.push(buf[i])) handleLine(lines.line(), lines.length());
      }
    }
  }

  void attempt() {
    if (!current.probe) {
      forwarded_seq = current.frame.seq;
      std::snprintf(forwarded_name, sizeof forwarded_name, "%s", current.name);
    }
    attempt_queued = hw.radio.send(reinterpret_cast<const uint8_t*>(&current.frame), sizeof current.frame);
  }

  void finish(bool delivered, uint32_t now_ms) {
    in_flight = false;
    status.conn_ok = delivered;
    led_state = delivered ? LED_IDLE : LED_ERROR;
    (void)now_ms;
    if (current.probe) {
      printStatus();
    } else if (!delivered) {
      char msg[96];
      protocol::formatErrorLine(ErrResult::NotDelivered, current.name, "not delivered to the float", msg,
                                sizeof msg);
      printLine(msg);
    }
  }

  void printStatus() {
    status.rssi_dbm = hw.radio.lastRssi();
    char line[protocol::kStatusLineMax];
    protocol::formatStatusLine(status, line, sizeof line);
    printLine(line);
  }

  void driveSend(uint32_t now_ms) {
    if (!in_flight) {
      if (queue_count == 0) return;
      current = queue[queue_head];
      queue_head = (queue_head + 1) % kQueueCap;
      --queue_count;
      in_flight = true;
      first_send_ms = now_ms;
      attempt();
      return;
    }
    const hal::SendResult result = attempt_queued ? hw.radio.sendResult() : hal::SendResult::Failed;
    if (result == hal::SendResult::Delivered) {
      finish(true, now_ms);
      return;
    }
    const bool window_open = now_ms - first_send_ms < config::ESPB_FORWARD_RETRY_MS;
    if (!window_open) {
      finish(false, now_ms);
      return;
    }
    if (result == hal::SendResult::Failed || result == hal::SendResult::Idle) attempt();  // same seq
  }

  // "<tag><8 lowercase hex>" at `offset` of a heartbeat's text, as a number; false when absent (an
  // older ESPA) or malformed.
  static bool readHex8(const ReplyFrame& f, size_t offset, const char* tag, uint32_t& out) {
    const char* p = f.text + offset;
    const size_t n = std::strlen(tag);
    if (std::strncmp(p, tag, n) != 0) return false;
    uint32_t v = 0;
    for (size_t i = 0; i < 8; ++i) {
      const char c = p[n + i];
      const int d = c >= '0' && c <= '9' ? c - '0' : (c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1);
      if (d < 0) return false;
      v = v << 4 | static_cast<uint32_t>(d);
    }
    out = v;
    return true;
  }

  // "CFG <8 hex>" behind the heartbeat's idle text (kHeartbeatCfgOffset): the float profile's hash;
  // "CT <8 hex>" at kHeartbeatContractOffset: the contract ESPA was built from.
  void readHashes(const ReplyFrame& f) {
    uint32_t v = 0;
    if (readHex8(f, kHeartbeatCfgOffset, "CFG ", v)) {
      status.has_cfg = true;
      status.cfg = v;
    }
    if (readHex8(f, kHeartbeatContractOffset, "CT ", v)) {
      status.has_float_contract = true;
      status.float_contract = v;
    }
  }

  // "MA <integer>" at kHeartbeatCurrentOffset: the float's current draw; an older ESPA sends none.
  void readCurrent(const ReplyFrame& f) {
    const char* p = f.text + kHeartbeatCurrentOffset;
    if (std::strncmp(p, "MA ", 3) != 0) return;
    p += 3;
    const bool negative = *p == '-';
    if (negative) ++p;
    long v = 0;
    int digits = 0;
    for (; *p >= '0' && *p <= '9' && digits < 6; ++p, ++digits) v = v * 10 + (*p - '0');
    if (digits == 0 || *p != '\0') return;
    status.has_current = true;
    status.current_ma = static_cast<int32_t>(negative ? -v : v);
  }

  void handleFrame(const ReplyFrame& f) {
    status.battery_mv = f.battery_mv;
    status.auto_mode = (f.flags & kFlagAutoMode) != 0;
    status.hil = (f.flags & kFlagSimulated) != 0;
    switch (static_cast<ReplyKind>(f.kind)) {
      case ReplyKind::Heartbeat: {
        if (awaiting_commit && f.seq == awaiting_seq) {
          awaiting_commit = false;
          // ESPA never learnt its ACK arrived, so it did not run the command: say so (in words and as
          // the signal the station acts on) before the idle line.
          if ((f.flags & kFlagNotCommitted) != 0) {
            char msg[96];
            std::snprintf(msg, sizeof msg, "# %s not committed: the float got no delivery report for its ACK",
                          awaiting_name);
            printLine(msg);
            char sig[protocol::kSignalLen];
            protocol::formatNotCommitted(sig, sizeof sig, awaiting_name, awaiting_seq,
                                         protocol::NotCommittedWhy::NoDeliveryReport);
            printLine(sig);
          }
        }
        readHashes(f);
        readCurrent(f);
        const int idle_state = (f.flags & kFlagHasData) != 0 ? 1 : 0;
        if (status.state_number != idle_state) printLine(idle_state == 1 ? kFloatIdleWithData : kFloatIdle);
        status.state_number = idle_state;
        return;
      }
      case ReplyKind::Ack:
        status.state_number = 2;
        if (have_last_ack && f.seq == last_ack_seq) return;  // ESPA re-acknowledged a retried frame
        have_last_ack = true;
        last_ack_seq = f.seq;
        awaiting_commit = f.seq == forwarded_seq;  // an ACK of the command ESPB sent last
        awaiting_seq = f.seq;
        std::snprintf(awaiting_name, sizeof awaiting_name, "%s", forwarded_name);
        printLine(f.text);
        return;
      case ReplyKind::Data:
        status.state_number = 2;
        if (have_last_data && f.send_id == last_data_id && now - last_data_ms < kDataResendWindowMs &&
            std::strncmp(last_data, f.text, sizeof last_data) == 0) {
          return;
        }
        have_last_data = true;
        last_data_id = f.send_id;
        last_data_ms = now;
        std::snprintf(last_data, sizeof last_data, "%s", f.text);
        printLine(f.text);
        return;
      case ReplyKind::Log:
        if ((f.flags & kFlagExecuting) != 0) status.state_number = 2;
        printf2("# ", f.text);
        return;
      case ReplyKind::Error:
        printFloatError(f.text);
        return;
      case ReplyKind::Signal:
        if ((f.flags & kFlagExecuting) != 0) status.state_number = 2;
        printSignal(f.text);
        return;
    }
  }

  void readRadio() {
    uint8_t buf[256];
    for (;;) {
      const size_t n = hw.radio.receive(buf, sizeof buf);
      if (n == 0) return;
      ReplyFrame frame;
      if (!decodeReplyFrame(buf, n, frame)) {
        char msg[80];
        std::snprintf(msg, sizeof msg, "# dropped a malformed frame from the float (%zu bytes)", n);
        printLine(msg);
        continue;
      }
      handleFrame(frame);
    }
  }

  void driveLed(uint32_t now_ms) {
    switch (led_state) {
      case LED_IDLE:
        hw.led.set(true);
        return;
      case LED_ERROR:
        hw.led.set((now_ms / kBlinkHalfPeriodMs) % 2 == 0);
        return;
      case LED_OFF:
        hw.led.set(false);
        return;
    }
  }
};

BridgeApp::BridgeApp(const BridgeHardware& hw) : impl_(new Impl(hw)) {}
BridgeApp::~BridgeApp() {
  delete impl_;
}

void BridgeApp::begin(uint32_t now_ms) {
  char line[48];
  std::snprintf(line, sizeof line, "# ESPB bridge ready (protocol %u)",
                static_cast<unsigned>(kProtocolVersion));
  impl_->printLine(line);
  impl_->driveLed(now_ms);
}

void BridgeApp::tick(uint32_t now_ms) {
  impl_->now = now_ms;
  impl_->readRadio();
  impl_->readUsb();
  impl_->driveSend(now_ms);
  impl_->driveLed(now_ms);
}

}  // namespace fs::espb
