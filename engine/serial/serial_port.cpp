#include "engine/serial/serial_port.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

#include "engine/core/error.hpp"

namespace olp::serial {

namespace {

// termios' speed constants, by rate.
constexpr std::array<std::pair<int, speed_t>, 13> kSpeeds = {{{300, B300},
                                                               {600, B600},
                                                               {1200, B1200},
                                                               {2400, B2400},
                                                               {4800, B4800},
                                                               {9600, B9600},
                                                               {19200, B19200},
                                                               {38400, B38400},
                                                               {57600, B57600},
                                                               {115200, B115200},
                                                               {230400, B230400},
                                                               {460800, B460800},
                                                               {921600, B921600}}};

speed_t speedConstant(int baud) {
  for (const auto& [rate, c] : kSpeeds)
    if (rate == baud) return c;
  throw InputError(fmt::format("--baud: expected one of 300, 600, 1200, 2400, 4800, 9600, 19200, "
                               "38400, 57600, 115200, 230400, 460800, 921600, got {}",
                               baud));
}

int rateOf(speed_t c) {
  for (const auto& [rate, k] : kSpeeds)
    if (k == c) return rate;
  return 0;
}

}  // namespace

std::string describe(const PortSettings& s) {
  const char p = s.parity == Parity::None ? 'N' : s.parity == Parity::Even ? 'E' : 'O';
  return fmt::format("{} baud, {}{}{}, {}", s.baud, s.data_bits, p, s.stop_bits,
                     s.rts_cts ? "RTS/CTS" : "no handshake");
}

bool operator==(const PortSettings& a, const PortSettings& b) {
  return a.baud == b.baud && a.data_bits == b.data_bits && a.parity == b.parity &&
         a.stop_bits == b.stop_bits && a.rts_cts == b.rts_cts;
}

void applySettings(termios& t, const PortSettings& s) {
  const speed_t speed = speedConstant(s.baud);
  if (s.data_bits < 5 || s.data_bits > 8)
    throw InputError(fmt::format("data bits: expected 5..8, got {}", s.data_bits));
  if (s.stop_bits != 1 && s.stop_bits != 2)
    throw InputError(fmt::format("stop bits: expected 1 or 2, got {}", s.stop_bits));
  cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  t.c_cflag |= CREAD | CLOCAL;
  t.c_cflag |= s.data_bits == 5 ? CS5 : s.data_bits == 6 ? CS6 : s.data_bits == 7 ? CS7 : CS8;
  if (s.parity != Parity::None) t.c_cflag |= PARENB;
  if (s.parity == Parity::Odd) t.c_cflag |= PARODD;
  if (s.stop_bits == 2) t.c_cflag |= CSTOPB;
  if (s.rts_cts) t.c_cflag |= CRTSCTS;
  // A parity error reads as a NUL, which no answer holds: the sender sees garbage, not a
  // plausible digit.
  if (s.parity != Parity::None) t.c_iflag |= INPCK;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
}

PortSettings settingsOf(const termios& t) {
  PortSettings s;
  s.baud = rateOf(cfgetospeed(&t));
  const tcflag_t size = t.c_cflag & CSIZE;
  s.data_bits = size == CS5 ? 5 : size == CS6 ? 6 : size == CS7 ? 7 : 8;
  s.parity = !(t.c_cflag & PARENB) ? Parity::None
             : (t.c_cflag & PARODD) ? Parity::Odd
                                    : Parity::Even;
  s.stop_bits = (t.c_cflag & CSTOPB) ? 2 : 1;
  s.rts_cts = (t.c_cflag & CRTSCTS) != 0;
  return s;
}

SerialPort SerialPort::open(const std::string& device, const PortSettings& s) {
  termios want{};
  applySettings(want, s);  // bad settings are refused before the device is touched
  // O_NONBLOCK: a port whose carrier is down must not hang the open.
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(device, 0, fmt::format("cannot open ({})", std::strerror(errno)));
  termios t{};
  if (!isatty(fd) || tcgetattr(fd, &t) != 0) {
    ::close(fd);
    throw InputError(device, 0, "not a serial port (a terminal device)");
  }
  applySettings(t, s);
  if (tcsetattr(fd, TCSANOW, &t) != 0 || tcgetattr(fd, &t) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(device, 0, fmt::format("cannot set {} ({})", describe(s), std::strerror(err)));
  }
  tcflush(fd, TCIOFLUSH);  // nothing left from before
  return SerialPort(fd, device, settingsOf(t));
}

SerialPort::SerialPort(int fd, std::string device, PortSettings kept)
    : fd_(fd), device_(std::move(device)), kept_(kept) {}

SerialPort::SerialPort(SerialPort&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      device_(std::move(o.device_)),
      kept_(o.kept_),
      pending_(std::move(o.pending_)) {}

SerialPort& SerialPort::operator=(SerialPort&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    device_ = std::move(o.device_);
    kept_ = o.kept_;
    pending_ = std::move(o.pending_);
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      // The handshake holds us back: wait until the line takes more (or goes away).
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) < 0 && errno != EINTR) return false;
      if (p.revents & (POLLHUP | POLLERR)) return false;
      continue;
    }
    return false;
  }
  return true;
}

ReadResult SerialPort::readLine(std::chrono::milliseconds timeout, size_t max_length) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  std::string raw;
  auto take = [&](size_t n) {
    raw += pending_.substr(0, n);
    pending_.erase(0, n);
  };
  for (;;) {
    // A whole line already read?
    while (!pending_.empty()) {
      const size_t end = pending_.find_first_of("\r\n");
      if (end == std::string::npos) {
        if (pending_.size() < max_length) break;
        std::string line = pending_.substr(0, max_length);
        take(max_length);
        return {ReadStatus::Line, std::move(line), std::move(raw)};
      }
      std::string line = pending_.substr(0, std::min(end, max_length));
      // The line end: CR, LF or CR LF.
      take(end + (pending_.compare(end, 2, "\r\n") == 0 ? 2 : 1));
      if (!line.empty()) return {ReadStatus::Line, std::move(line), std::move(raw)};
    }
    const auto now = Clock::now();
    if (now >= deadline) return {ReadStatus::Timeout, pending_, raw + pending_};
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count();
    pollfd p{fd_, POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0) {
      if (errno == EINTR) continue;  // a signal: keep waiting for the answer
      return {ReadStatus::Closed, pending_, raw + pending_};
    }
    if (n == 0) continue;
    char buf[256];
    const ssize_t got = ::read(fd_, buf, sizeof buf);
    if (got > 0) {
      pending_.append(buf, static_cast<size_t>(got));
      continue;
    }
    if (got < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (p.revents & (POLLHUP | POLLERR)) return {ReadStatus::Closed, pending_, raw + pending_};
      continue;
    }
    return {ReadStatus::Closed, pending_, raw + pending_};  // EOF or EIO: the other end is gone
  }
}

}  // namespace olp::serial
