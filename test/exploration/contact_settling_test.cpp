// Which readings of a contact are haptic ground truth: all those above F_trav, and the others
// once the bumper has moved the settle distance from where the contact began.
#include "haptic_exploration/exploration/detail/contact_settling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace haptic_exploration::detail {
namespace {

constexpr double kFtrav_N = 2.0;

Eigen::Vector2d at(double x_m) { return {x_m, 0.0}; }

TEST(ContactSettling, KeepsReadingsAtOrBelowFtravOnlyOnceTheContactSettled) {
  ContactSettling contact(0.15);
  EXPECT_FALSE(contact.isGroundTruth(at(1.00), 0.3, kFtrav_N));  // the contact begins at 1.00
  EXPECT_FALSE(contact.isGroundTruth(at(1.10), 1.4, kFtrav_N));
  EXPECT_FALSE(contact.isGroundTruth(at(1.14), 2.0, kFtrav_N));  // F_trav is not above it
  EXPECT_TRUE(contact.isGroundTruth(at(1.16), 1.9, kFtrav_N));   // 0.16 m in: settled
  // Settled for the rest of the contact, even where the bumper swings back a little.
  EXPECT_TRUE(contact.isGroundTruth(at(1.12), 0.5, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(1.25), 2.4, kFtrav_N));
}

TEST(ContactSettling, AReadingAboveFtravIsGroundTruthAtOnce) {
  // A rigid object stalls the robot: the bumper never gets 0.15 m in.
  ContactSettling contact(0.15);
  EXPECT_FALSE(contact.isGroundTruth(at(2.0), 1.0, kFtrav_N));  // the hinge deflecting
  EXPECT_TRUE(contact.isGroundTruth(at(2.005), 2.01, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(2.006), 1500.0, kFtrav_N));
  // Still not settled: a reading at or below F_trav is dropped.
  EXPECT_FALSE(contact.isGroundTruth(at(2.006), 1.8, kFtrav_N));
}

TEST(ContactSettling, EndAndAFreeStretchBeginANewContact) {
  ContactSettling contact(0.15);
  EXPECT_FALSE(contact.isGroundTruth(at(0.0), 1.0, kFtrav_N));
  EXPECT_FALSE(contact.isGroundTruth(at(0.1), 1.0, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(0.2), 1.0, kFtrav_N));
  contact.end();                                                // the probe is over
  EXPECT_FALSE(contact.isGroundTruth(at(0.2), 1.0, kFtrav_N));  // begins again at 0.2
  EXPECT_FALSE(contact.isGroundTruth(at(0.3), 1.0, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(0.4), 1.0, kFtrav_N));
  // With the plate free over more than 0.15 m of the same push (no contact reading between),
  // the next reading begins a new contact, where the plate meets the next obstacle.
  EXPECT_TRUE(contact.isGroundTruth(at(0.5), 1.0, kFtrav_N));   // 0.1 m after: the same one
  EXPECT_FALSE(contact.isGroundTruth(at(0.7), 1.0, kFtrav_N));  // 0.2 m after: a new one
  EXPECT_FALSE(contact.isGroundTruth(at(0.8), 1.0, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(0.9), 1.0, kFtrav_N));
}

TEST(ContactSettling, ZeroDistanceKeepsEveryContactReading) {
  ContactSettling contact(0.0);
  EXPECT_TRUE(contact.isGroundTruth(at(0.0), 0.2, kFtrav_N));
  EXPECT_TRUE(contact.isGroundTruth(at(0.01), 0.3, kFtrav_N));
  contact.end();
  EXPECT_TRUE(contact.isGroundTruth(at(5.0), 0.2, kFtrav_N));
}

TEST(ContactSettling, RefusesANegativeOrNonFiniteDistance) {
  EXPECT_THROW(ContactSettling(-0.01), std::invalid_argument);
  EXPECT_THROW(ContactSettling(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(ContactSettling(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration::detail
