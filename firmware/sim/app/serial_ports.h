// ESPB's USB serial as the station sees it: a pseudo-terminal (raw mode) and a TCP server on
// 127.0.0.1 that pyserial opens as socket://127.0.0.1:PORT. Bytes from either go to ESPB; ESPB's
// output goes to both. Non-blocking throughout: output nobody can take is dropped, as on a USB CDC
// port with no host attached.
#pragma once

#include <poll.h>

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
  bool clientAttached();  // a process has the slave side open
  std::string read();     // what the client wrote (empty when none)
  void write(const std::string& data);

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
  int port() const { return port_; }
  void addPollFds(std::vector<pollfd>& fds) const;
  // Accepts new clients (refused while `accepting` is false) and returns the bytes they sent.
  std::string service(bool accepting);
  void write(const std::string& data);
  void dropClients();
  size_t clients() const { return clients_.size(); }

 private:
  int listen_fd_ = -1;
  int port_ = 0;
  std::vector<int> clients_;
};

}  // namespace fs::sim
