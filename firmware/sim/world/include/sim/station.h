// The headless run's virtual mission station: talks to ESPB's USB serial exactly as the real
// station does (text lines), sends GO until GO_RECVD, polls STATUS until the float is back with
// data, downloads with LISTENING until STOP_DATA, and keeps every line it received.
#pragma once

#include <string>
#include <vector>

#include "sim/devices.h"
#include "sim/scenario.h"

namespace fs::sim {

struct StationLine {
  double t_s;
  std::string text;
};

class VirtualStation {
 public:
  enum class Phase { WaitBoot, Setup, AwaitGoAck, Mission, Download, Done, GaveUp };

  VirtualStation(const RunParams& run, bool send_go) : run_(run), send_go_(send_go) {}

  // Reads ESPB's output and writes the next command, at simulated time t_s.
  void poll(double t_s, SimConsole& port);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::Done || phase_ == Phase::GaveUp; }
  const std::vector<StationLine>& lines() const { return lines_; }
  double goAcceptedS() const { return go_accepted_s_; }
  double backWithDataS() const { return back_s_; }
  double downloadDoneS() const { return download_done_s_; }
  int goSent() const { return go_sent_; }
  const std::vector<std::string>& livePackets() const { return live_; }    // JSON during the mission
  const std::vector<std::string>& downloaded() const { return records_; }  // JSON from LISTENING
  double preDescentRxS() const { return pre_descent_rx_s_; }
  const std::string& preDescentPacket() const { return pre_descent_; }
  bool stopDataSeen() const { return stop_data_; }
  std::string giveUpReason() const { return give_up_; }
  // What each run.setup line got back (its ACK or the ERR line).
  const std::vector<std::string>& setupReplies() const { return setup_replies_; }

 private:
  void send(SimConsole& port, const char* line);
  void onLine(double t_s, const std::string& line, SimConsole& port);
  void giveUp(const std::string& why);
  void sendSetup(double t_s, SimConsole& port);

  RunParams run_;
  bool send_go_;
  Phase phase_ = Phase::WaitBoot;
  std::string partial_;
  std::vector<StationLine> lines_;
  std::vector<std::string> live_;
  std::vector<std::string> records_;
  std::string pre_descent_;
  double pre_descent_rx_s_ = -1.0;
  double last_send_s_ = -1e9;
  double last_poll_s_ = -1e9;
  double last_data_s_ = -1.0;
  double go_accepted_s_ = -1.0;
  double back_s_ = -1.0;
  double download_start_s_ = -1.0;
  double download_done_s_ = -1.0;
  int go_sent_ = 0;
  int listening_sent_ = 0;
  bool stop_data_ = false;
  std::string give_up_;
  size_t setup_index_ = 0;
  std::string setup_ack_;
  bool setup_bench_job_ = false;  // the line in flight starts a bench job: wait for its "# done"
  bool awaiting_job_end_ = false;
  double job_end_s_ = 0.0;
  std::vector<std::string> setup_replies_;
};

}  // namespace fs::sim
