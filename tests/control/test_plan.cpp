#include <gtest/gtest.h>

#include <limits>

#include "stylewalk/control/Plan.hpp"

namespace control = stylewalk::control;

namespace {
// Contact on [0, 1), a swing, contact on [1.6, inf).
control::ContactSequence twoContacts() {
  control::ContactSequence c;
  control::Footstep a, b;
  a.t_on = 0, a.t_off = 1.0;
  b.t_on = 1.6, b.t_off = std::numeric_limits<double>::infinity();
  c.steps = {a, b};
  return c;
}
}  // namespace

TEST(ContactSequence, ActiveAndLastStartedStepAgreeInContactAndDifferInTheSwing) {
  const auto c = twoContacts();
  EXPECT_EQ(c.activeAt(0.5), 0);
  EXPECT_EQ(c.lastStartedBy(0.5), 0);
  EXPECT_EQ(c.activeAt(1.2), -1);       // swinging
  EXPECT_EQ(c.lastStartedBy(1.2), 0);   // the contact it left
  EXPECT_EQ(c.nextAfter(1.2), 1);       // and the one it lands on
  EXPECT_EQ(c.activeAt(2.0), 1);
  EXPECT_EQ(c.lastStartedBy(2.0), 1);
  EXPECT_EQ(c.lastStartedBy(-0.1), -1);  // before the first contact
}
