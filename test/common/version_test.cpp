#include "haptic_exploration/version.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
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
  std::smatch match;
  const std::string xml = text.str();
  ASSERT_TRUE(std::regex_search(xml, match, std::regex("<version>([0-9.]+)</version>")));
  EXPECT_EQ(versionString(), match[1].str());
}

}  // namespace
}  // namespace haptic_exploration
