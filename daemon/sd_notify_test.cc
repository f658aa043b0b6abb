// sd_notify against a unix datagram socket standing in for the service manager.
#include "daemon/sd_notify.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace amaius {
namespace {

TEST(SdNotify, SendsStateToTheNotifySocketAndNothingWithoutOne) {
  unsetenv("NOTIFY_SOCKET");
  EXPECT_FALSE(SdNotify("READY=1"));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("amaius_notify_" + std::to_string(getpid())))
          .string();
  std::filesystem::remove(path);
  const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  setenv("NOTIFY_SOCKET", path.c_str(), 1);
  EXPECT_TRUE(SdNotify("READY=1\nSTATUS=surveying"));
  char buffer[128] = {};
  const ssize_t size = recv(fd, buffer, sizeof(buffer), 0);
  EXPECT_EQ(std::string(buffer, static_cast<size_t>(std::max<ssize_t>(size, 0))),
            "READY=1\nSTATUS=surveying");
  close(fd);
  std::filesystem::remove(path);
  unsetenv("NOTIFY_SOCKET");
  setenv("WATCHDOG_USEC", "10000000", 1);
  ASSERT_TRUE(WatchdogPeriod());
  EXPECT_EQ(WatchdogPeriod()->count(), 5000000);
  unsetenv("WATCHDOG_USEC");
  EXPECT_FALSE(WatchdogPeriod());
}

}  // namespace
}  // namespace amaius
