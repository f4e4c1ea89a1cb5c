#include "sim/station.h"

#include <cstdio>
#include <cstring>

#include "float_common.h"

namespace fs::sim {

namespace {
bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}
constexpr double kListeningSilenceS = 20.0;  // resend LISTENING if the replay goes quiet this long
constexpr int kListeningTries = 4;
constexpr double kJobEndMarginS = 2.0;  // after a bench job's nominal end, when its "# done" was lost

// How long the bench job a setup line starts runs: SYRINGE_SET u dur_s, PID_HOLD depth dur_s,
// PID_STEP depth (60 s, PidBenchJob::kStepDurationMs).
double benchJobSeconds(const std::string& line) {
  char name[16] = {};
  double a = 0.0, dur = 0.0;
  const int n = std::sscanf(line.c_str(), "%15s %lf %lf", name, &a, &dur);
  if (std::strcmp(name, "PID_STEP") == 0) return 60.0;
  return n == 3 ? dur : 0.0;
}
}  // namespace

void VirtualStation::send(SimConsole& port, const char* line) {
  port.feed(line, std::strlen(line));
  port.feed("\n", 1);
}

void VirtualStation::giveUp(const std::string& why) {
  give_up_ = why;
  phase_ = Phase::GaveUp;
}

void VirtualStation::sendSetup(double t_s, SimConsole& port) {
  if (setup_index_ >= run_.setup.size()) {
    if (!run_.go) {
      phase_ = Phase::Done;
      return;
    }
    phase_ = Phase::AwaitGoAck;
    send(port, "GO");
    ++go_sent_;
    last_send_s_ = t_s;
    return;
  }
  const std::string& line = run_.setup[setup_index_];
  const size_t end = line.find_first_of(" \t");
  const std::string name = line.substr(0, end);
  const CommandSpec* spec = findCommand(name.c_str(), name.size());
  setup_ack_ = spec ? spec->ack : "";
  setup_bench_job_ = name == "SYRINGE_SET" || name == "PID_HOLD" || name == "PID_STEP";
  send(port, line.c_str());
  last_send_s_ = t_s;
}

void VirtualStation::onLine(double t_s, const std::string& line, SimConsole& port) {
  lines_.push_back({t_s, line});
  const bool json = !line.empty() && line.front() == '{';
  if (phase_ == Phase::Setup) {
    const bool err = startsWith(line, "ERR ");
    if (awaiting_job_end_) {
      // The bench job's log ends with "# done" or "# aborted ..." (forwarded by radio: lost while
      // the antenna is under water, so the job's own duration ends the wait as well; see poll).
      if (line == "# done" || startsWith(line, "# aborted")) {
        awaiting_job_end_ = false;
        ++setup_index_;
        sendSetup(t_s, port);
      }
      return;
    }
    if (line == setup_ack_ && setup_bench_job_) {
      setup_replies_.push_back(run_.setup[setup_index_] + " -> " + line);
      awaiting_job_end_ = true;
      last_send_s_ = t_s;
      job_end_s_ = t_s + benchJobSeconds(run_.setup[setup_index_]) + kJobEndMarginS;
      return;
    }
    if (line == setup_ack_ || err) {
      setup_replies_.push_back(run_.setup[setup_index_] + " -> " + line);
      ++setup_index_;
      sendSetup(t_s, port);
    } else if (startsWith(line, "# busy")) {
      last_send_s_ = t_s - run_.go_retry_s + 0.5;  // ESPA still booting: try again shortly
    }
    return;
  }
  if (phase_ == Phase::AwaitGoAck && line == "GO_RECVD") {
    go_accepted_s_ = t_s;
    phase_ = Phase::Mission;
    last_poll_s_ = t_s;
    return;
  }
  if (phase_ == Phase::Mission || phase_ == Phase::AwaitGoAck) {
    if (json) {
      live_.push_back(line);
      if (pre_descent_.empty() && line.find("\"type\":\"pre_descent\"") != std::string::npos) {
        pre_descent_ = line;
        pre_descent_rx_s_ = t_s;
      }
      return;
    }
    const bool back = line == kFloatIdleWithData || startsWith(line, "CONNECTED_W_DATA |");
    if (phase_ == Phase::Mission && back) {
      back_s_ = t_s;
      if (!run_.download) {
        phase_ = Phase::Done;
        return;
      }
      phase_ = Phase::Download;
      download_start_s_ = t_s;
      last_data_s_ = t_s;
      send(port, "LISTENING");
      ++listening_sent_;
    }
    return;
  }
  if (phase_ == Phase::Download) {
    if (json) {
      records_.push_back(line);
      last_data_s_ = t_s;
    } else if (line == kStopData) {
      stop_data_ = true;
      download_done_s_ = t_s;
      phase_ = Phase::Done;
    }
  }
}

void VirtualStation::poll(double t_s, SimConsole& port) {
  partial_ += port.takeOutput();
  for (size_t nl; (nl = partial_.find('\n')) != std::string::npos;) {
    std::string line = partial_.substr(0, nl);
    partial_.erase(0, nl + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) onLine(t_s, line, port);
  }
  if (t_s > run_.max_sim_s && !finished()) giveUp("run.max_sim_s reached");
  // Like the real station: poll STATUS now and then (not during a download, which has its own pace).
  const bool polling = phase_ == Phase::WaitBoot || phase_ == Phase::Setup || phase_ == Phase::Mission ||
                       phase_ == Phase::Done;
  if (polling && t_s - last_poll_s_ >= run_.status_poll_s) {
    send(port, "STATUS");
    last_poll_s_ = t_s;
  }
  switch (phase_) {
    case Phase::WaitBoot:
      if (!send_go_) {
        phase_ = Phase::Mission;
      } else if (t_s >= run_.go_at_s) {
        phase_ = Phase::Setup;
        sendSetup(t_s, port);
      }
      break;
    case Phase::Setup:
      // No reply: resend the same line (never while a bench job it started is running).
      if (awaiting_job_end_ && t_s >= job_end_s_) {
        awaiting_job_end_ = false;
        ++setup_index_;
        sendSetup(t_s, port);
      } else if (!awaiting_job_end_ && t_s - last_send_s_ >= run_.go_retry_s) {
        sendSetup(t_s, port);
      }
      break;
    case Phase::AwaitGoAck:
      if (t_s - last_send_s_ >= run_.go_retry_s) {
        send(port, "GO");
        ++go_sent_;
        last_send_s_ = t_s;
      }
      break;
    case Phase::Mission:
      break;
    case Phase::Download:
      if (t_s - download_start_s_ > run_.download_timeout_s) {
        giveUp("download timed out (no STOP_DATA)");
      } else if (t_s - last_data_s_ > kListeningSilenceS) {
        if (listening_sent_ >= kListeningTries) {
          giveUp("LISTENING sent " + std::to_string(listening_sent_) + " times without STOP_DATA");
        } else {
          send(port, "LISTENING");
          ++listening_sent_;
          last_data_s_ = t_s;
        }
      }
      break;
    case Phase::Done:
    case Phase::GaveUp:
      break;
  }
}

}  // namespace fs::sim
