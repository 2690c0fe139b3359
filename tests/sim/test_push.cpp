#include <gtest/gtest.h>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/sim/Push.hpp"

using stylewalk::sim::parsePush;

TEST(Push, ParsesAllFields) {
  const auto p = parsePush("t=2.5,f=68,dur=0.2,dir=right,body=l_upper_arm");
  EXPECT_DOUBLE_EQ(p.t_s, 2.5);
  EXPECT_DOUBLE_EQ(p.force_n, 68);
  EXPECT_DOUBLE_EQ(p.duration_s, 0.2);
  EXPECT_DOUBLE_EQ(p.dir_deg, 270);
  EXPECT_EQ(p.body, "l_upper_arm");
  EXPECT_DOUBLE_EQ(parsePush("t=1,f=3,dir=45").dir_deg, 45);
  EXPECT_EQ(parsePush("t=1,f=3").body, "chest");
  EXPECT_DOUBLE_EQ(parsePush("t=1,f=3,dir=backward").dir_deg, 180);
}

TEST(Push, RejectsBadSpecsWithTheField) {
  auto message = [](const char* spec) {
    try {
      parsePush(spec);
    } catch (const stylewalk::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("t=1,f=abc").find("f must be a number"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,dir=up").find("dir must be a number"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,size=2").find("unknown field 'size'"), std::string::npos);
  EXPECT_NE(message("f=3").find("t and f are required"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,dur=0").find("dur > 0"), std::string::npos);
  EXPECT_NE(message("t=1,f").find("expected key=value"), std::string::npos);
}
