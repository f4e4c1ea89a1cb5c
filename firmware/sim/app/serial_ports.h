// ESPB's USB serial as the station sees it: a pseudo-terminal (raw mode) and a TCP server on
// 127.0.0.1 that pyserial opens as socket://127.0.0.1:PORT. Bytes from either go to ESPB; ESPB's
// output goes to both. Non-blocking throughout: output nobody can take is dropped, as on a USB CDC
// port with no host attached.
#pragma once

#include <poll.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fs::sim {

class PtyPort {
 public:
  PtyPort() = default;
  ~PtyPort();
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;

  bool open(std::string& error);
  const std::string& path() const { return path_; }
  bool clientAttached();                  // a process has the slave side open
  std::string read();                     // what the client wrote (empty when none)
  size_t write(const std::string& data);  // bytes the pty took
  size_t unread() const;                  // bytes written that the client has not read yet

 private:
  int master_ = -1;
  std::string path_;
};

class TcpServer {
 public:
  TcpServer() = default;
  ~TcpServer();
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  bool listen(int port, std::string& error);  // port 0: the kernel picks a free one
  // Unplugged: no longer listening, so a connect is refused as opening a pulled USB device fails
  // (accepting and closing would look to the station like a port that opens and drops at once).
  void stopListening();
  int port() const { return port_; }
  void addPollFds(std::vector<pollfd>& fds) const;
  // Accepts new clients (refused while `accepting` is false) and returns the bytes they sent.
  std::string service(bool accepting);
  void write(const std::string& data);
  void dropClients();
  size_t clients() const { return clients_.size(); }
  // With a secret, a client is served only once its first line is exactly that secret (the station
  // sends it); any other first line (an HTTP request from a web page, a stray tool) closes it unread.
  void requireSecret(std::string secret) { secret_ = std::move(secret); }

 private:
  struct Client {
    int fd;
    bool trusted;
    std::string first;  // bytes of the first line so far, while not yet trusted
  };
  bool admit(Client& c, std::string& out);  // false: close it
  int listen_fd_ = -1;
  int port_ = 0;
  std::string secret_;
  std::vector<Client> clients_;
};

// A UART's pace: bytes leave no faster than baud / 10 per second (8N1: a start bit, 8 data bits and
// a stop bit per byte), in wall-clock time, as the station sees a USB-serial bridge. Bytes that come
// faster wait in order (ESPB's TX buffer; a real ESPB's Serial.write blocks once its 2 KiB buffer is
// full, float-sim keeps them queued instead and reports the peak). baud 0: unpaced.
class LinePacer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LinePacer(uint32_t baud = 0) { setBaud(baud); }
  void setBaud(uint32_t baud) { byte_time_ = baud ? std::chrono::duration<double>(10.0 / baud) : Byte{0}; }
  bool paced() const { return byte_time_.count() > 0; }
  void push(const std::string& bytes, Clock::time_point now);
  // The bytes whose turn on the line has come by `now`.
  std::string take(Clock::time_point now);
  size_t backlog() const { return queue_.size() - head_; }
  size_t peakBacklog() const { return peak_; }
  void clear();

 private:
  using Byte = std::chrono::duration<double>;
  Byte byte_time_{0};
  std::string queue_;
  size_t head_ = 0;
  size_t peak_ = 0;
  Clock::time_point line_free_{};  // when the line has sent every byte released so far
};

// ESPB's USB port as a device the station can lose: unplug closes the pty (the station's reads fail,
// as when a USB cable is yanked) and drops the TCP clients; replug creates a new pty, under the same
// /dev/pts name if the kernel hands it out again or under a new one (`new_name`, as a re-enumerated
// ttyUSBn), and points the optional stable link (udev's /dev/serial/by-id) at it. The optional
// transcript holds every line of ESPB's output the station's side took off the port.
class StationPort {
 public:
  using EventSink = std::function<void(const std::string& event, const std::string& pty)>;

  StationPort() = default;
  ~StationPort();
  StationPort(const StationPort&) = delete;
  StationPort& operator=(const StationPort&) = delete;

  bool open(int tcp_port, const std::string& link_path, const std::string& transcript_path,
            EventSink on_event, std::string& error);
  // Both directions at `baud` (8N1); 0 moves bytes as fast as the CPU does (for fast tests).
  void setBaud(uint32_t baud) {
    to_station_.setBaud(baud);
    to_espb_.setBaud(baud);
  }
  size_t peakBacklog() const { return to_station_.peakBacklog(); }  // ESPB's output waiting, at most
  const std::string& ptyPath() const { return pty_ ? pty_->path() : no_pty_; }
  int tcpPort() const { return tcp_.port(); }
  void requireTcpSecret(std::string secret) { tcp_.requireSecret(std::move(secret)); }
  bool plugged() const { return pty_ != nullptr; }
  uint64_t replugs() const { return replugs_; }

  void addPollFds(std::vector<pollfd>& fds) const { tcp_.addPollFds(fds); }
  // Bytes the station sent (none while closed or unplugged), at the line's pace.
  std::string service(bool closed);
  // ESPB's output, onto the line at its pace; dropped while unplugged, as by a USB port with no host.
  void deliver(const std::string& out);
  // Called every loop: `closed` = the port should be gone. Unplugs once the station has read what
  // was already delivered (or after a short grace), replugs when the port is back.
  void follow(bool closed, bool new_name);

 private:
  void unplug();
  bool replug(bool new_name);
  void transcribe(const std::string& delivered);
  void forgetUnread(size_t unread);
  void pointLink();

  void write(const std::string& out);

  LinePacer to_station_;  // ESPB's TX
  LinePacer to_espb_;     // ESPB's RX
  std::unique_ptr<PtyPort> pty_;
  std::unique_ptr<PtyPort> spacer_;  // holds the old pts number so a replug gets a new one
  TcpServer tcp_;
  std::string link_path_;
  std::string last_path_;  // the pty the last unplug took away
  std::string no_pty_;
  EventSink on_event_;
  bool pty_client_ = false;
  std::chrono::steady_clock::time_point opened_at_{};  // when the current pty client attached
  bool pty_spoke_ = false;                             // it has written since
  bool draining_ = false;  // closed: waiting for the station to read what it was already sent
  std::chrono::steady_clock::time_point drain_start_{};
  uint64_t replugs_ = 0;
  // transcript
  std::FILE* transcript_ = nullptr;
  std::string partial_;     // delivered bytes after the last newline
  uint64_t delivered_ = 0;  // bytes delivered since start
  struct Mark {
    uint64_t end;  // delivered_ at the end of the line
    long offset;   // transcript size before the line
  };
  std::deque<Mark> recent_;  // the lines still in the pty's buffer could be among these
};

}  // namespace fs::sim
