// Just over 400 lines: the pty, the TCP server, the UART pacer and the port that ties them (plug,
// drain, replug, transcript) share one set of descriptors and one notion of what was delivered.
#include "serial_ports.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace fs::sim {

namespace {
void setNonBlocking(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
}
}  // namespace

PtyPort::~PtyPort() {
  if (master_ >= 0) ::close(master_);
}

bool PtyPort::open(std::string& error) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
    error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
    return false;
  }
  const char* name = ptsname(master_);
  if (!name) {
    error = "ptsname failed";
    return false;
  }
  path_ = name;
  // Raw mode on the slave (no echo, no line editing, no CR/LF translation), like a USB CDC port.
  // The settings belong to the pty pair and outlive this descriptor.
  const int slave = ::open(name, O_RDWR | O_NOCTTY);
  if (slave >= 0) {
    termios tio{};
    if (tcgetattr(slave, &tio) == 0) {
      cfmakeraw(&tio);
      cfsetispeed(&tio, B115200);
      cfsetospeed(&tio, B115200);
      tcsetattr(slave, TCSANOW, &tio);
    }
    ::close(slave);
  }
  setNonBlocking(master_);
  return true;
}

bool PtyPort::clientAttached() {
  // With no process holding the slave open the master reports a hang-up.
  pollfd p{master_, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return false;
  return (p.revents & POLLHUP) == 0;
}

std::string PtyPort::read() {
  std::string out;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) break;  // EAGAIN: nothing; EIO: no client
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

size_t PtyPort::write(const std::string& data) {
  size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(master_, data.data() + off, data.size() - off);
    if (n <= 0) break;  // client not reading: drop the rest
    off += static_cast<size_t>(n);
  }
  return off;
}

size_t PtyPort::unread() const {
  const int slave = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (slave < 0) return 0;
  int n = 0;
  if (ioctl(slave, FIONREAD, &n) != 0) n = 0;
  ::close(slave);
  return n > 0 ? static_cast<size_t>(n) : 0;
}

void LinePacer::push(const std::string& bytes, Clock::time_point now) {
  if (bytes.empty()) return;
  if (backlog() == 0 && line_free_ < now) line_free_ = now;  // an idle line starts sending now
  queue_ += bytes;
  if (backlog() > peak_) peak_ = backlog();
}

std::string LinePacer::take(Clock::time_point now) {
  if (!paced()) {
    std::string all = queue_.substr(head_);
    clear();
    return all;
  }
  // A byte leaves once the line has finished the bytes before it.
  size_t n = 0;
  if (line_free_ <= now && backlog() > 0) {
    const double waited = std::chrono::duration<double>(now - line_free_).count();
    n = std::min(backlog(), static_cast<size_t>(waited / byte_time_.count()) + 1);
    line_free_ += std::chrono::duration_cast<Clock::duration>(byte_time_ * static_cast<double>(n));
  }
  std::string out = queue_.substr(head_, n);
  head_ += n;
  if (head_ == queue_.size()) {
    queue_.clear();
    head_ = 0;
  } else if (head_ > 65536 && head_ * 2 > queue_.size()) {
    queue_.erase(0, head_);  // keep the buffer from growing with what was already sent
    head_ = 0;
  }
  return out;
}

void LinePacer::clear() {
  queue_.clear();
  head_ = 0;
}

TcpServer::~TcpServer() {
  dropClients();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

bool TcpServer::listen(int port, std::string& error) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(listen_fd_, 4) != 0) {
    error = "cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    return false;
  }
  socklen_t len = sizeof addr;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  setNonBlocking(listen_fd_);
  return true;
}

void TcpServer::stopListening() {
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
}

void TcpServer::addPollFds(std::vector<pollfd>& fds) const {
  if (listen_fd_ >= 0) fds.push_back({listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) fds.push_back({c.fd, POLLIN, 0});
}

bool TcpServer::admit(Client& c, std::string& out) {
  constexpr size_t kMaxFirstLine = 256;
  const size_t nl = c.first.find('\n');
  if (nl == std::string::npos) return c.first.size() <= kMaxFirstLine;
  std::string line = c.first.substr(0, nl);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != secret_) return false;
  c.trusted = true;
  out += c.first.substr(nl + 1);
  c.first.clear();
  return true;
}

std::string TcpServer::service(bool accepting) {
  while (listen_fd_ >= 0) {
    const int c = ::accept(listen_fd_, nullptr, nullptr);
    if (c < 0) break;
    if (!accepting) {
      ::close(c);
      continue;
    }
    setNonBlocking(c);
    const int one = 1;
    setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    clients_.push_back({c, secret_.empty(), {}});
  }
  std::string out;
  char buf[512];
  for (size_t i = 0; i < clients_.size();) {
    Client& client = clients_[i];
    bool closed = false;
    for (;;) {
      const ssize_t n = ::recv(client.fd, buf, sizeof buf, 0);
      if (n > 0) {
        if (client.trusted) {
          out.append(buf, static_cast<size_t>(n));
          continue;
        }
        client.first.append(buf, static_cast<size_t>(n));
        if (!admit(client, out)) {
          closed = true;
          break;
        }
        continue;
      }
      closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
      break;
    }
    if (closed) {
      ::close(client.fd);
      clients_.erase(clients_.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  return out;
}

void TcpServer::write(const std::string& data) {
  if (data.empty()) return;
  for (const Client& client : clients_) {
    if (!client.trusted) continue;  // nothing of ESPB's for a connection that has not said the secret
    const int c = client.fd;
    size_t off = 0;
    while (off < data.size()) {
      const ssize_t n = ::send(c, data.data() + off, data.size() - off, MSG_NOSIGNAL);
      if (n <= 0) break;  // a client that does not read loses output rather than stalling the pool
      off += static_cast<size_t>(n);
    }
  }
}

void TcpServer::dropClients() {
  for (const Client& c : clients_) ::close(c.fd);
  clients_.clear();
}

namespace {
using Clock = std::chrono::steady_clock;
// After the port closes, what was already sent is left this long to be read before the pty goes.
constexpr auto kDrainMin = std::chrono::milliseconds(20);  // the kernel's flip buffer settles
constexpr auto kDrainMax = std::chrono::milliseconds(500);
constexpr uint64_t kRecentBytes = 1u << 20;                  // more than a pty buffers
constexpr auto kOpenSettle = std::chrono::milliseconds(20);  // a client's open() to its first read
}  // namespace

StationPort::~StationPort() {
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  if (transcript_) std::fclose(transcript_);
}

bool StationPort::open(int tcp_port, const std::string& link_path, const std::string& transcript_path,
                       EventSink on_event, std::string& error) {
  link_path_ = link_path;
  on_event_ = std::move(on_event);
  if (!transcript_path.empty()) {
    transcript_ = std::fopen(transcript_path.c_str(), "w");
    if (!transcript_) {
      error = "cannot write the serial transcript " + transcript_path + ": " + std::strerror(errno);
      return false;
    }
  }
  pty_ = std::make_unique<PtyPort>();
  if (!pty_->open(error) || !tcp_.listen(tcp_port, error)) return false;
  pointLink();
  if (!link_path_.empty() && ::access(link_path_.c_str(), F_OK) != 0) {
    error = "cannot create the pty link " + link_path_ + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

std::string StationPort::service(bool closed) {
  std::string in = tcp_.service(!closed && plugged());
  const auto now = Clock::now();
  const bool attached = pty_ && pty_->clientAttached();
  if (attached && !pty_client_) {
    opened_at_ = now;
    pty_spoke_ = false;
  }
  pty_client_ = attached;
  if (pty_client_) {
    const std::string from_pty = pty_->read();
    pty_spoke_ = pty_spoke_ || !from_pty.empty();
    in += from_pty;
  }
  to_espb_.push(in, now);
  return to_espb_.take(now);
}

void StationPort::deliver(const std::string& out) {
  // Closing: nothing more goes out (what was already sent is left to be read, see follow()).
  if (!pty_ || draining_) return;
  const auto now = Clock::now();
  to_station_.push(out, now);
  write(to_station_.take(now));
}

void StationPort::write(const std::string& out) {
  if (out.empty()) return;
  // A port being opened is not reading yet (pyserial flushes its input as it opens): what the line
  // carries meanwhile is lost, as on a real port, and not in the transcript. A client that has
  // written has finished opening.
  const bool reading = pty_client_ && (pty_spoke_ || Clock::now() - opened_at_ >= kOpenSettle);
  const size_t to_pty = reading ? pty_->write(out) : 0;
  tcp_.write(out);
  if (reading) {
    transcribe(out.substr(0, to_pty));
  } else if (tcp_.clients() > 0) {
    transcribe(out);
  }
}

void StationPort::follow(bool closed, bool new_name) {
  if (closed && pty_) {
    if (!draining_) {
      draining_ = true;
      drain_start_ = Clock::now();
      // What was still waiting for the line never leaves ESPB: the port is gone.
      to_station_.clear();
      to_espb_.clear();
    }
    const auto waited = Clock::now() - drain_start_;
    const size_t unread = pty_client_ ? pty_->unread() : 0;
    if ((waited >= kDrainMin && unread == 0) || waited >= kDrainMax) {
      forgetUnread(unread);
      unplug();
    }
  } else if (!closed && !pty_) {
    replug(new_name);
  } else if (!closed) {
    draining_ = false;  // reopened before the unplug completed
  }
}

void StationPort::unplug() {
  to_station_.clear();
  to_espb_.clear();
  last_path_ = pty_->path();
  pty_.reset();  // closing the master hangs up the station's side
  tcp_.dropClients();
  tcp_.stopListening();
  if (!link_path_.empty()) ::unlink(link_path_.c_str());
  pty_client_ = false;
  draining_ = false;
  partial_.clear();  // a line cut by the unplug reached nobody whole
  if (on_event_) on_event_("unplugged", last_path_);
}

bool StationPort::replug(bool new_name) {
  // The kernel hands out the lowest free pts number, usually the one the unplug freed. For a new
  // name that pty is held as a spacer; the previous spacer goes only after, so it is not reused.
  std::string error;
  auto pty = std::make_unique<PtyPort>();
  bool ok = pty->open(error);
  if (ok && new_name && pty->path() == last_path_) {
    auto spacer = std::move(pty);
    pty = std::make_unique<PtyPort>();
    ok = pty->open(error);
    spacer_ = std::move(spacer);
  } else {
    spacer_.reset();
  }
  if (ok) ok = tcp_.listen(tcp_.port(), error);  // the same port, as a USB device keeps its name
  if (!ok) {
    if (on_event_) on_event_("replug_failed", error);
    return false;
  }
  pty_ = std::move(pty);
  ++replugs_;
  pointLink();
  if (on_event_) on_event_("replugged", pty_->path());
  return true;
}

void StationPort::pointLink() {
  if (link_path_.empty() || !pty_) return;
  const std::string tmp = link_path_ + ".tmp";
  ::unlink(tmp.c_str());
  if (::symlink(pty_->path().c_str(), tmp.c_str()) == 0) ::rename(tmp.c_str(), link_path_.c_str());
}

void StationPort::transcribe(const std::string& delivered) {
  if (!transcript_ || delivered.empty()) {
    delivered_ += delivered.size();
    return;
  }
  uint64_t pos = delivered_ - partial_.size();  // stream offset of partial_[0]
  partial_ += delivered;
  delivered_ += delivered.size();
  size_t start = 0;
  for (size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string line = partial_.substr(start, nl - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;  // the station journals no empty lines either
    const long offset = std::ftell(transcript_);
    std::fputs(line.c_str(), transcript_);
    std::fputc('\n', transcript_);
    recent_.push_back({pos + nl + 1, offset});
  }
  partial_.erase(0, start);
  while (!recent_.empty() && recent_.front().end + kRecentBytes < delivered_) recent_.pop_front();
  std::fflush(transcript_);
}

void StationPort::forgetUnread(size_t unread) {
  // Lines still in the pty when it goes were never read by the station: not in the transcript.
  if (!transcript_ || unread == 0) return;
  const uint64_t consumed = delivered_ - unread;
  while (!recent_.empty() && recent_.back().end > consumed) {
    const long offset = recent_.back().offset;
    recent_.pop_back();
    std::fflush(transcript_);
    if (ftruncate(fileno(transcript_), offset) == 0) std::fseek(transcript_, offset, SEEK_SET);
  }
}

}  // namespace fs::sim
