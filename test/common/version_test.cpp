#include "haptic_exploration/version.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace haptic_exploration {
namespace {

// package.xml is the one place the version is written; the library must report that one.
TEST(Version, IsPackageXmlsVersion) {
  std::ifstream in(std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/package.xml");
  ASSERT_TRUE(in) << "package.xml not found";
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  const std::string open = "<version>", close = "</version>";
  const std::size_t begin = xml.find(open);
  ASSERT_NE(begin, std::string::npos) << "package.xml has no <version>";
  const std::size_t end = xml.find(close, begin);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(versionString(), xml.substr(begin + open.size(), end - begin - open.size()));
}

}  // namespace
}  // namespace haptic_exploration
