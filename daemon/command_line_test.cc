#include "daemon/command_line.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace amaius {
namespace {

using ::testing::HasSubstr;

CommandLine Spec() {
  CommandLine cli("tool --in FILE", "does things");
  cli.Option("in", "FILE", "input").Option("set", "K=V", "override", true).Flag("fast", "go fast");
  return cli;
}

TEST(CommandLine, ParsesValuesFlagsAndEqualsForm) {
  CommandLine cli = Spec();
  cli.Parse({"--in", "a.mp4", "--fast", "--set=x=1", "--set", "y=2"});
  EXPECT_EQ(cli.Get("in"), "a.mp4");
  EXPECT_TRUE(cli.Has("fast"));
  EXPECT_EQ(cli.GetAll("set"), (std::vector<std::string>{"x=1", "y=2"}));
  EXPECT_FALSE(cli.Has("help"));
}

TEST(CommandLine, RejectsUnknownOptionsMissingValuesAndRepeats) {
  EXPECT_THROW(Spec().Parse({"--out", "x"}), UsageError);
  EXPECT_THROW(Spec().Parse({"--in"}), UsageError);
  EXPECT_THROW(Spec().Parse({"--in", "a", "--in", "b"}), UsageError);
  EXPECT_THROW(Spec().Parse({"--fast=yes"}), UsageError);
  EXPECT_THROW(Spec().Parse({"stray"}), UsageError);
}

TEST(CommandLine, PositionalCountsAreChecked) {
  CommandLine cli = Spec();
  cli.Positionals("IMAGE...", "images", 1, -1);
  EXPECT_THROW(CommandLine(cli).Parse({}), UsageError);
  cli.Parse({"a.jpg", "b.jpg"});
  EXPECT_EQ(cli.positionals().size(), 2u);
}

TEST(CommandLine, IntegersAreRangeChecked) {
  CommandLine cli = Spec();
  cli.Parse({"--in", "12"});
  EXPECT_EQ(cli.GetInt("in", 0, 1, 100), 12);
  EXPECT_EQ(cli.GetInt("missing", 7, 1, 100), 7);
  EXPECT_THROW(cli.GetInt("in", 0, 1, 10), UsageError);
  CommandLine words = Spec();
  words.Parse({"--in", "12x"});
  EXPECT_THROW(words.GetInt("in", 0, 1, 100), UsageError);
}

TEST(CommandLine, HelpDescribesEveryOption) {
  const std::string help = Spec().Help();
  EXPECT_THAT(help, HasSubstr("usage: tool --in FILE"));
  EXPECT_THAT(help, HasSubstr("--in FILE"));
  EXPECT_THAT(help, HasSubstr("--set K=V"));
  EXPECT_THAT(help, HasSubstr("(repeatable)"));
  EXPECT_THAT(help, HasSubstr("--fast"));
  EXPECT_THAT(help, HasSubstr("--help"));
}

}  // namespace
}  // namespace amaius
