#include "io/serial.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "io/io_error.h"
#include "io/reactor.h"
#include "io/test/io_test_util.h"

namespace hilsim::io {
namespace {

using test::make_test_frame;
using test::run_until;
using test::TestFrameReader;

// a pseudo-terminal: the endpoint opens the slave by name, the test plays the board on the master
struct Pty {
  Pty() {
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    path = name;
    termios tio{};
    tcgetattr(master, &tio);
    cfmakeraw(&tio);
    tcsetattr(master, TCSANOW, &tio);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() {
    if (master >= 0) close(master);
    if (slave >= 0) close(slave);
  }
  int master = -1;
  int slave = -1;
  std::string path;
};

TEST(Serial, OpensRaw8N1AtTheRequestedBaud) {
  Reactor reactor;
  Pty pty;
  SerialEndpoint serial(reactor, "fc", pty.path, 921600);
  ASSERT_TRUE(serial.connected());
  EXPECT_EQ(serial.description(), "serial " + pty.path + " 921600");
  termios tio{};
  ASSERT_EQ(tcgetattr(serial.fd(), &tio), 0);
  EXPECT_EQ(cfgetospeed(&tio), static_cast<speed_t>(B921600));
  EXPECT_EQ(cfgetispeed(&tio), static_cast<speed_t>(B921600));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
  EXPECT_EQ(tio.c_iflag & (IXON | IXOFF | ICRNL), 0u);
  EXPECT_EQ(tio.c_oflag & OPOST, 0u);
}

TEST(Serial, DataBothWays) {
  Reactor reactor;
  Pty pty;
  SerialEndpoint serial(reactor, "fc", pty.path, 921600);

  // board -> endpoint: bytes with every value, including \r \n and XON/XOFF
  std::vector<std::uint8_t> in;
  serial.set_receiver([&](Endpoint&, const std::uint8_t* d, std::size_t n) { in.insert(in.end(), d, d + n); });
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(write(pty.master, all.data(), all.size()), 256);
  ASSERT_TRUE(run_until(reactor, [&] { return in.size() == 256; }));
  EXPECT_EQ(in, all);

  // endpoint -> board: more than the pty buffer holds, so writes go partial
  TestFrameReader board;
  std::vector<std::uint32_t> accepted;
  for (std::uint32_t seq = 0; seq < 300; ++seq) {
    const auto f = make_test_frame(seq, 100 + seq % 80);
    if (serial.send(f.data(), f.size())) accepted.push_back(seq);
  }
  ASSERT_TRUE(run_until(reactor, [&] {
    std::uint8_t buf[512];
    ssize_t n;
    while ((n = read(pty.master, buf, sizeof buf)) > 0) board.feed(buf, static_cast<std::size_t>(n));
    return board.sequences.size() == accepted.size();
  }));
  EXPECT_EQ(board.sequences, accepted);
  EXPECT_EQ(board.corrupt, 0);
  EXPECT_EQ(serial.stats().tx_frames, accepted.size());
  EXPECT_EQ(accepted.size() + serial.stats().tx_dropped_full, 300u);
}

TEST(Serial, StandardRatesUpTo3MbitAreAccepted) {
  Reactor reactor;
  Pty pty;
  for (std::uint32_t baud :
       {9600u, 57600u, 115200u, 230400u, 460800u, 500000u, 921600u, 1000000u, 1500000u, 2000000u, 3000000u}) {
    EXPECT_TRUE(SerialEndpoint::is_supported_baud(baud)) << baud;
    SerialEndpoint serial(reactor, "fc", pty.path, baud);
    EXPECT_EQ(serial.baud(), baud);
  }
  EXPECT_FALSE(SerialEndpoint::is_supported_baud(12345));
  EXPECT_FALSE(SerialEndpoint::is_supported_baud(3500000));
  EXPECT_FALSE(SerialEndpoint::is_supported_baud(0));
}

TEST(Serial, BadBaudIsRefusedByName) {
  Reactor reactor;
  Pty pty;
  try {
    SerialEndpoint serial(reactor, "fc", pty.path, 12345);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("endpoint 'fc' (serial " + pty.path + " 12345): unsupported baud rate 12345"), std::string::npos)
        << msg;
    EXPECT_NE(msg.find("921600"), std::string::npos) << msg;  // lists what is supported
  }
}

TEST(Serial, MissingDeviceNamesIt) {
  Reactor reactor;
  try {
    SerialEndpoint serial(reactor, "fc", "/dev/hilsim-no-such-tty", 115200);
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "endpoint 'fc' (serial /dev/hilsim-no-such-tty 115200): No such file or directory");
  }
}

TEST(Serial, HangUpReportsDownAndTheDeviceIsReopened) {
  // the endpoint opens a symlink, so the test decides what a reopen finds
  char dir_template[] = "/tmp/hilsim-serial-XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string link = dir + "/ttyFC";
  Reactor reactor;
  auto pty = std::make_unique<Pty>();
  ASSERT_EQ(symlink(pty->path.c_str(), link.c_str()), 0);
  EndpointConfig cfg;
  cfg.reconnect_min_ns = 5 * kNsPerMs;
  cfg.reconnect_max_ns = 10 * kNsPerMs;
  SerialEndpoint serial(reactor, "fc", link, 115200, cfg);
  std::vector<LinkEvent> events;
  serial.set_link_handler([&](Endpoint&, LinkEvent e) { events.push_back(e); });
  std::string in;
  serial.set_receiver(
      [&](Endpoint&, const std::uint8_t* d, std::size_t n) { in.append(reinterpret_cast<const char*>(d), n); });

  // the board goes away, and its device with it
  unlink(link.c_str());
  pty.reset();
  ASSERT_TRUE(run_until(reactor, [&] { return !serial.connected(); }));
  EXPECT_EQ(events, std::vector<LinkEvent>{LinkEvent::kDown});
  const std::uint64_t errors = serial.stats().rx_errors;
  ASSERT_TRUE(run_until(reactor, [&] { return serial.stats().rx_errors >= errors + 2; }));  // failed reopens
  EXPECT_FALSE(serial.connected());

  // it comes back
  pty = std::make_unique<Pty>();
  ASSERT_EQ(symlink(pty->path.c_str(), link.c_str()), 0);
  ASSERT_TRUE(run_until(reactor, [&] { return serial.connected(); }));
  EXPECT_EQ(events, (std::vector<LinkEvent>{LinkEvent::kDown, LinkEvent::kUp}));
  EXPECT_EQ(serial.reopen_count(), 1u);
  ASSERT_EQ(write(pty->master, "ok", 2), 2);
  ASSERT_TRUE(run_until(reactor, [&] { return in == "ok"; }));
  unlink(link.c_str());
  rmdir(dir.c_str());
}

}  // namespace
}  // namespace hilsim::io
