// The serial port (docs/send.md, "The line"): the RV-M1's settings as termios bits, applied to
// a real pseudo-terminal and read back through another descriptor, lines read with deadlines,
// and the other end going away.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>

#include "engine/core/error.hpp"
#include "engine/serial/pty.hpp"
#include "engine/serial/serial_port.hpp"

namespace olp::serial {
namespace {

using namespace std::chrono_literals;

TEST(SerialSettings, TheRvm1sLineAsTermiosBits) {
  termios t{};
  applySettings(t, PortSettings{});
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS7));
  EXPECT_TRUE(t.c_cflag & PARENB);
  EXPECT_FALSE(t.c_cflag & PARODD);
  EXPECT_TRUE(t.c_cflag & CSTOPB);
  EXPECT_TRUE(t.c_cflag & CRTSCTS);
  EXPECT_TRUE(t.c_cflag & CREAD);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B9600));
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B9600));
  // Raw bytes: no echo, no line editing, no CR/LF translation either way, no signals.
  EXPECT_FALSE(t.c_lflag & (ECHO | ICANON | ISIG | IEXTEN));
  EXPECT_FALSE(t.c_iflag & (ICRNL | INLCR | IGNCR | IXON));
  EXPECT_FALSE(t.c_oflag & OPOST);
  EXPECT_EQ(settingsOf(t), PortSettings{});
  EXPECT_EQ(describe(PortSettings{}), "9600 baud, 7E2, RTS/CTS");

  applySettings(t, PortSettings{19200, 8, Parity::Odd, 1, false});
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_TRUE(t.c_cflag & PARODD);
  EXPECT_FALSE(t.c_cflag & (CSTOPB | CRTSCTS));
  EXPECT_EQ(describe(settingsOf(t)), "19200 baud, 8O1, no handshake");
}

TEST(SerialSettings, RefusesWhatTermiosCannotSay) {
  termios t{};
  try {
    applySettings(t, PortSettings{9601});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--baud: expected one of 300, 600, 1200, 2400, 4800, 9600, 19200, 38400, 57600, "
                 "115200, 230400, 460800, 921600, got 9601");
  }
  EXPECT_THROW(applySettings(t, PortSettings{9600, 9}), InputError);
  EXPECT_THROW(applySettings(t, PortSettings{9600, 7, Parity::Even, 3}), InputError);
}

TEST(SerialPort, OpensAPseudoTerminalAsTheRvm1WantsIt) {
  PseudoTerminal pty;
  struct stat st {};
  ASSERT_EQ(stat(pty.path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  SerialPort port = SerialPort::open(pty.path(), PortSettings{});
  // Read back through a descriptor of its own.
  const int fd = ::open(pty.path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  termios t{};
  ASSERT_EQ(tcgetattr(fd, &t), 0);
  ::close(fd);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B9600));
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B9600));
  EXPECT_TRUE(t.c_cflag & CSTOPB);
  EXPECT_TRUE(t.c_cflag & CRTSCTS);
  EXPECT_FALSE(t.c_lflag & (ECHO | ICANON | ISIG));
  EXPECT_FALSE(t.c_iflag & (ICRNL | IXON));
  EXPECT_FALSE(t.c_oflag & OPOST);
  // Linux's pseudo-terminals carry 8 bits without parity whatever is asked (there is no wire);
  // the port says what the device kept.
  EXPECT_EQ(port.kept(), settingsOf(t));
  EXPECT_EQ(port.kept().baud, 9600);
  EXPECT_EQ(port.kept().stop_bits, 2);
  EXPECT_TRUE(port.kept().rts_cts);
}

TEST(SerialPort, ReadsLinesWithADeadline) {
  PseudoTerminal pty;
  SerialPort port = SerialPort::open(pty.path(), PortSettings{});
  ASSERT_EQ(::write(pty.master(), "0\r\n+1.0,", 8), 8);
  ReadResult r = port.readLine(1s);
  EXPECT_EQ(r.status, ReadStatus::Line);
  EXPECT_EQ(r.line, "0");
  // Half a line, then nothing: a timeout with what came.
  const auto t0 = std::chrono::steady_clock::now();
  r = port.readLine(150ms);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(r.status, ReadStatus::Timeout);
  EXPECT_EQ(r.line, "+1.0,");
  EXPECT_GE(waited, 150ms);
  EXPECT_LT(waited, 1s);
  ASSERT_EQ(::write(pty.master(), "+2.0\r", 5), 5);
  r = port.readLine(1s);
  EXPECT_EQ(r.line, "+1.0,+2.0");
  // What the sender writes arrives as written, CR and all.
  ASSERT_TRUE(port.write("MO 1\r"));
  char buf[16];
  ssize_t n = -1;
  for (int i = 0; i < 100 && n <= 0; ++i) {
    n = ::read(pty.master(), buf, sizeof buf);
    if (n <= 0) usleep(1000);
  }
  ASSERT_EQ(n, 5);
  EXPECT_EQ(std::string(buf, 5), "MO 1\r");
}

TEST(SerialPort, TheOtherEndGoingAwayIsClosedNotATimeout) {
  auto pty = std::make_unique<PseudoTerminal>();
  SerialPort port = SerialPort::open(pty->path(), PortSettings{});
  pty.reset();
  const auto t0 = std::chrono::steady_clock::now();
  const ReadResult r = port.readLine(5s);
  EXPECT_EQ(r.status, ReadStatus::Closed);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST(SerialPort, SaysWhyItCannotOpen) {
  try {
    SerialPort::open("/nonexistent/tty", PortSettings{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/tty: cannot open (No such file or directory)");
  }
  try {
    SerialPort::open("/dev/null", PortSettings{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/dev/null: not a serial port (a terminal device)");
  }
}

}  // namespace
}  // namespace olp::serial
