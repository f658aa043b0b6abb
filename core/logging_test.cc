#include "core/logging.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config_reader.h"

namespace amaius {
namespace {

using std::chrono::milliseconds;

TEST(RateLimiter, AllowsOnePerIntervalAndCountsTheRest) {
  RateLimiter limiter(milliseconds(1000));
  EXPECT_TRUE(limiter.Allow(milliseconds(0)));
  EXPECT_EQ(limiter.suppressed(), 0u);
  EXPECT_FALSE(limiter.Allow(milliseconds(10)));
  EXPECT_FALSE(limiter.Allow(milliseconds(999)));
  EXPECT_TRUE(limiter.Allow(milliseconds(1000)));
  EXPECT_EQ(limiter.suppressed(), 2u);
  EXPECT_TRUE(limiter.Allow(milliseconds(5000)));
  EXPECT_EQ(limiter.suppressed(), 0u);
}

TEST(Logging, ModuleLoggersWriteToTheConfiguredFileAtTheConfiguredLevel) {
  const auto path = std::filesystem::temp_directory_path() / "amaius_logging_test.log";
  std::filesystem::remove(path);
  ConfigureLogging({.level = "warn", .file = path.string()});
  auto logger = ModuleLogger("logging_test");
  EXPECT_EQ(ModuleLogger("logging_test"), logger);
  logger->info("hidden line");
  logger->warn("visible line");
  logger->flush();
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("visible line"), std::string::npos);
  EXPECT_NE(text.str().find("[logging_test]"), std::string::npos);
  EXPECT_EQ(text.str().find("hidden line"), std::string::npos);
  ConfigureLogging({});
}

TEST(Logging, UnopenableLogFileIsAConfigError) {
  // A regular file cannot be a folder, so its "child" cannot be created.
  const auto blocker = std::filesystem::temp_directory_path() / "amaius_logging_blocker";
  std::ofstream(blocker) << "x";
  EXPECT_THROW(ConfigureLogging({.level = "info", .file = (blocker / "amaius.log").string()}),
               ConfigError);
}

}  // namespace
}  // namespace amaius
