// The emulators' faults on real loopback sockets: loss and duplication at their rates, reordering
// as a swap with the next datagram, extra delay, and the silent gap.
#include "sim/fault_injector.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>

namespace amaius {
namespace {

namespace asio = boost::asio;
using udp = asio::ip::udp;

class FaultInjectorTest : public ::testing::Test {
 protected:

  // Sends "0".."count-1" through the faults and returns what arrived, in order.
  std::vector<int> Pass(const EmulatorFaults& faults, int count) {
    FaultInjector injector(io_, faults, 3);
    injector.StartClock();
    std::vector<int> got;
    for (int i = 0; i < count; ++i) {
      injector.Send(sender_, receiver_.local_endpoint(), std::to_string(i));
      Drain(got);  // as it goes: the socket's buffer is small
    }
    io_.run_for(std::chrono::milliseconds(200));  // delayed sends go out
    io_.restart();
    Drain(got);
    return got;
  }

  void Drain(std::vector<int>& got) {
    std::array<char, 64> buffer{};
    while (receiver_.available() > 0) {
      const size_t size = receiver_.receive(asio::buffer(buffer));
      got.push_back(std::stoi(std::string(buffer.data(), size)));
    }
  }

  asio::io_context io_;
  udp::socket sender_{io_, {asio::ip::make_address("127.0.0.1"), 0}};
  udp::socket receiver_{io_, {asio::ip::make_address("127.0.0.1"), 0}};
};

TEST_F(FaultInjectorTest, NoFaultsPassesEverythingInOrder) {
  const std::vector<int> got = Pass({}, 200);
  ASSERT_EQ(got.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(got[static_cast<size_t>(i)], i);
}

TEST_F(FaultInjectorTest, LosesAndDuplicatesAtTheirRates) {
  const std::vector<int> lossy = Pass({.loss_percent = 20}, 1000);
  EXPECT_NEAR(static_cast<double>(lossy.size()), 800, 60);
  const std::vector<int> doubled = Pass({.duplicate_percent = 20}, 1000);
  EXPECT_NEAR(static_cast<double>(doubled.size()), 1200, 60);
  EXPECT_EQ(std::set<int>(doubled.begin(), doubled.end()).size(), 1000u);  // copies, nothing new
}

TEST_F(FaultInjectorTest, ReordersByHoldingOneBackAndDelays) {
  const std::vector<int> reordered = Pass({.reorder_percent = 30}, 300);
  int swaps = 0;
  for (size_t i = 1; i < reordered.size(); ++i) swaps += reordered[i] < reordered[i - 1];
  EXPECT_GT(swaps, 30);
  EXPECT_GE(reordered.size(), 299u);  // at most the last one is still held
  FaultInjector injector(io_, {.extra_delay_ms = 50}, 1);
  injector.Send(sender_, receiver_.local_endpoint(), std::string_view("late"));
  EXPECT_EQ(receiver_.available(), 0u);  // not sent yet
  io_.run_for(std::chrono::milliseconds(150));
  EXPECT_GT(receiver_.available(), 0u);
}

TEST_F(FaultInjectorTest, SilentGapSendsNothing) {
  FaultInjector injector(io_, {.silent_from_s = 0, .silent_for_s = 60}, 1);
  EXPECT_FALSE(injector.Silent());  // the clock starts with the controller
  injector.StartClock();
  EXPECT_TRUE(injector.Silent());
  injector.Send(sender_, receiver_.local_endpoint(), std::string_view("x"));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(receiver_.available(), 0u);
}

}  // namespace
}  // namespace amaius
