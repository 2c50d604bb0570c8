#include <gtest/gtest.h>

#include "common/tool_common.hpp"

namespace haptic_exploration::tools {
namespace {

CommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "tool");
  return CommandLine(static_cast<int>(args.size()), args.data(), {"out", "seed", "mode"},
                     {"help", "verbose"});
}

TEST(CommandLine, ReadsValuesFlagsAndInlineValues) {
  const auto cl = parse({"--out", "dir", "--seed=7", "--verbose"});
  EXPECT_EQ(cl.required("out"), "dir");
  EXPECT_EQ(cl.integer("seed", 0), 7);
  EXPECT_TRUE(cl.flag("verbose"));
  EXPECT_FALSE(cl.flag("help"));
  EXPECT_EQ(cl.value("mode", "proposed"), "proposed");
}

TEST(CommandLine, RejectsUnknownMissingAndRepeatedOptions) {
  EXPECT_THROW(parse({"--bogus", "1"}), UsageError);
  EXPECT_THROW(parse({"--out"}), UsageError);
  EXPECT_THROW(parse({"--out", "a", "--out", "b"}), UsageError);
  EXPECT_THROW(parse({"positional"}), UsageError);
  EXPECT_THROW(parse({"--verbose=yes"}), UsageError);
}

TEST(CommandLine, NumbersMustParseCompletely) {
  EXPECT_THROW(parse({"--seed", "12abc"}).integer("seed", 0), UsageError);
  EXPECT_THROW(parse({"--seed", "nan"}).number("seed", 0), UsageError);
  EXPECT_DOUBLE_EQ(parse({"--seed", "2.5"}).number("seed", 0), 2.5);
  try {
    parse({}).required("out");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos);
  }
}

TEST(SplitList, TrimsAndDropsEmptyItems) {
  EXPECT_EQ(splitList(" A, B ,,C "), (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_TRUE(splitList("").empty());
}

}  // namespace
}  // namespace haptic_exploration::tools
