#include "serial_ports.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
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

void PtyPort::write(const std::string& data) {
  size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(master_, data.data() + off, data.size() - off);
    if (n <= 0) break;  // client not reading: drop the rest
    off += static_cast<size_t>(n);
  }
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

void TcpServer::addPollFds(std::vector<pollfd>& fds) const {
  fds.push_back({listen_fd_, POLLIN, 0});
  for (int c : clients_) fds.push_back({c, POLLIN, 0});
}

std::string TcpServer::service(bool accepting) {
  for (;;) {
    const int c = ::accept(listen_fd_, nullptr, nullptr);
    if (c < 0) break;
    if (!accepting) {
      ::close(c);
      continue;
    }
    setNonBlocking(c);
    const int one = 1;
    setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    clients_.push_back(c);
  }
  std::string out;
  char buf[512];
  for (size_t i = 0; i < clients_.size();) {
    bool closed = false;
    for (;;) {
      const ssize_t n = ::recv(clients_[i], buf, sizeof buf, 0);
      if (n > 0) {
        out.append(buf, static_cast<size_t>(n));
        continue;
      }
      closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
      break;
    }
    if (closed) {
      ::close(clients_[i]);
      clients_.erase(clients_.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  return out;
}

void TcpServer::write(const std::string& data) {
  if (data.empty()) return;
  for (int c : clients_) {
    size_t off = 0;
    while (off < data.size()) {
      const ssize_t n = ::send(c, data.data() + off, data.size() - off, MSG_NOSIGNAL);
      if (n <= 0) break;  // a client that does not read loses output rather than stalling the pool
      off += static_cast<size_t>(n);
    }
  }
}

void TcpServer::dropClients() {
  for (int c : clients_) ::close(c);
  clients_.clear();
}

}  // namespace fs::sim
