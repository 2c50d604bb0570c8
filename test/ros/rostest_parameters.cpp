// Runs under rostest (parameters.test): ParamReader reading a namespace from the server.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "parameters.hpp"

namespace haptic_exploration::nodes {
namespace {

TEST(ParamReaderOnServer, ReadsTheNodesPrivateNamespaceAndNamesUnreadKeys) {
  ros::NodeHandle pnh("~");
  ParamReader reader = ParamReader::fromNodeHandle(pnh);
  double t_trav_m = 0.12;
  double f_trav_N = 0.0;
  bool learning = true;
  double untouched = 7.0;
  std::vector<double> torque_nm;
  EXPECT_TRUE(reader.read("t_trav_m", t_trav_m));
  EXPECT_TRUE(reader.read("f_trav_N", f_trav_N));
  EXPECT_TRUE(reader.read("learning", learning));
  EXPECT_FALSE(reader.read("not_set", untouched));
  {
    ParamReader::Scope scope(reader, "calibration");
    reader("torque_nm", torque_nm);
  }
  EXPECT_DOUBLE_EQ(t_trav_m, 0.15);
  EXPECT_DOUBLE_EQ(f_trav_N, 2.0);
  EXPECT_FALSE(learning);
  EXPECT_DOUBLE_EQ(untouched, 7.0);
  EXPECT_EQ(torque_nm, (std::vector<double>{0.0, 0.17, 0.34}));
  EXPECT_EQ(reader.unreadKeys(), (std::vector<std::string>{"/param_probe/calibration/force_n",
                                                           "/param_probe/mispelt_key"}));
  EXPECT_EQ(reader.warnUnread(), 2u);
}

TEST(ParamReaderOnServer, EmptyNamespaceKeepsDefaults) {
  ros::NodeHandle nh("/nothing_here");
  ParamReader reader = ParamReader::fromNodeHandle(nh);
  double value = 3.0;
  EXPECT_FALSE(reader.read("x", value));
  EXPECT_DOUBLE_EQ(value, 3.0);
  EXPECT_TRUE(reader.unreadKeys().empty());
}

}  // namespace
}  // namespace haptic_exploration::nodes

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "param_probe");
  return RUN_ALL_TESTS();
}
