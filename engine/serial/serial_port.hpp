#pragma once
// A serial port as the RV-M1's controller wants it (docs/send.md): termios behind one small
// class, raw bytes, the line settings applied and read back, reads with a deadline.

#include <termios.h>

#include <chrono>
#include <string>
#include <string_view>

namespace olp::serial {

enum class Parity { None, Even, Odd };

/// Line settings. The defaults are the RV-M1's: 9600 baud, 7 data bits, even parity, 2 stop
/// bits, RTS/CTS handshake (docs/rvm1.md).
struct PortSettings {
  int baud = 9600;
  int data_bits = 7;  ///< 5..8
  Parity parity = Parity::Even;
  int stop_bits = 2;  ///< 1 or 2
  bool rts_cts = true;
};

/// "9600 baud, 7E2, RTS/CTS".
std::string describe(const PortSettings& s);
/// Whether two settings are the same.
bool operator==(const PortSettings& a, const PortSettings& b);

/// Sets `t` to raw bytes (no echo, no line editing, no translation of CR or LF, no signals)
/// with the settings `s`. Throws InputError for a baud rate termios has no constant for, data
/// bits outside 5..8 or stop bits other than 1 and 2.
void applySettings(termios& t, const PortSettings& s);
/// The settings that `t` holds.
PortSettings settingsOf(const termios& t);

/// What a read with a deadline gave.
enum class ReadStatus {
  Line,     ///< a line, its CR or LF taken off
  Timeout,  ///< nothing whole before the deadline
  Closed,   ///< the other end hung up or the device went away
};

struct ReadResult {
  ReadStatus status = ReadStatus::Timeout;
  std::string line;  ///< the line; for Timeout or Closed, the bytes of an unfinished one
  std::string raw;   ///< every byte this read took off the line, line ends included
};

/// An open serial device (a USB adapter's /dev/ttyUSB0, a pseudo-terminal). Move-only; closes
/// on destruction.
class SerialPort {
 public:
  /// Opens `device` and applies `s`. Throws InputError "DEVICE: cannot open (reason)" and
  /// "DEVICE: not a serial port (a terminal device)" for anything that takes no settings.
  static SerialPort open(const std::string& device, const PortSettings& s);
  SerialPort(SerialPort&& o) noexcept;
  SerialPort& operator=(SerialPort&& o) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  const std::string& device() const { return device_; }
  /// The settings the device kept, read back after applying them: a pseudo-terminal keeps
  /// the baud rate, stop bits and handshake but always carries 8 bits without parity.
  const PortSettings& kept() const { return kept_; }

  /// Writes every byte; false when the other end has gone (nothing more can be sent).
  bool write(std::string_view bytes);
  /// The next line (ended by CR or LF; empty lines are passed over) within `timeout`. A
  /// signal does not cut the wait short. Lines longer than `max_length` are cut there.
  ReadResult readLine(std::chrono::milliseconds timeout, size_t max_length = 256);

  int fd() const { return fd_; }

 private:
  SerialPort(int fd, std::string device, PortSettings kept);
  int fd_ = -1;
  std::string device_;
  PortSettings kept_;
  std::string pending_;  // bytes read past the last line
};

}  // namespace olp::serial
