#include <gtest/gtest.h>

#include <functional>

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
  EXPECT_NE(message("t=1,f=abc").find("f must be a finite number"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,dir=up").find("dir must be a finite number"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,size=2").find("unknown field 'size'"), std::string::npos);
  EXPECT_NE(message("f=3").find("t and f are required"), std::string::npos);
  EXPECT_NE(message("t=1,f=3,dur=0").find("dur > 0"), std::string::npos);
  EXPECT_NE(message("t=1,f").find("expected key=value"), std::string::npos);
}

namespace {
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const stylewalk::io::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Push, ScenarioPushesFromConfig) {
  auto c = stylewalk::io::Config::fromString(
      "[[pushes]]\nlabel = \"A\"\nt = 10.0\nforce = 50\nduration = 0.2\ndir = \"backward\"\nbody = \"r_shoulder_2\"\n"
      "[[pushes]]\nt = 20.0\nforce = 68.0\ndir = 300\n",
      "scenario.toml");
  const auto pushes = stylewalk::sim::pushesFromConfig(c);
  ASSERT_EQ(pushes.size(), 2u);
  EXPECT_EQ(pushes[0].label, "A");
  EXPECT_DOUBLE_EQ(pushes[0].t_s, 10.0);
  EXPECT_DOUBLE_EQ(pushes[0].force_n, 50.0);
  EXPECT_DOUBLE_EQ(pushes[0].duration_s, 0.2);
  EXPECT_DOUBLE_EQ(pushes[0].dir_deg, 180.0);
  EXPECT_EQ(pushes[0].body, "r_shoulder_2");
  EXPECT_DOUBLE_EQ(pushes[1].duration_s, 0.1);  // the defaults of --push
  EXPECT_DOUBLE_EQ(pushes[1].dir_deg, 300.0);
  EXPECT_EQ(pushes[1].body, "chest");
  EXPECT_NO_THROW(c.rejectUnknown());
  auto none = stylewalk::io::Config::fromString("[plant]\nseed = 1\n");
  EXPECT_TRUE(stylewalk::sim::pushesFromConfig(none).empty());
}

TEST(Push, BadScenarioPushesNameTheKey) {
  auto error = [](const std::string& toml) {
    auto c = stylewalk::io::Config::fromString(toml, "s.toml");
    return errorOf([&] { stylewalk::sim::pushesFromConfig(c); });
  };
  EXPECT_NE(error("[[pushes]]\nt = 1.0\nforce = -68.0\n").find("key 'pushes[0].force'"), std::string::npos);
  EXPECT_NE(error("[[pushes]]\nt = -1.0\nforce = 6.0\n").find("key 'pushes[0].t'"), std::string::npos);
  EXPECT_NE(error("[[pushes]]\nforce = 6.0\n").find("key 'pushes[0].t': required"), std::string::npos);
  EXPECT_NE(error("[[pushes]]\nt = 1.0\n").find("key 'pushes[0].force': required"), std::string::npos);
  EXPECT_NE(error("[[pushes]]\nt = 1.0\nforce = 6.0\ndir = \"up\"\n").find("key 'pushes[0].dir'"), std::string::npos);
  EXPECT_NE(error("[[pushes]]\nt = 1.0\nforce = 6.0\n[[pushes]]\nt = 1.0\nforce = \"a\"\n").find("key 'pushes[1].force'"),
            std::string::npos);
  EXPECT_NE(error("pushes = 3\n").find("key 'pushes': expected an array of tables"), std::string::npos);
  // an unknown body, against the model
  auto c = stylewalk::io::Config::fromString("[[pushes]]\nt = 1.0\nforce = 6.0\nbody = \"nose\"\n", "s.toml");
  const auto pushes = stylewalk::sim::pushesFromConfig(c);
  const auto model = stylewalk::robot::loadModel(stylewalk::robot::defaultModelPath());
  const std::string msg = errorOf([&] { stylewalk::sim::checkPushBodies(pushes, model.get()); });
  EXPECT_NE(msg.find("config s.toml: key 'pushes[0].body': the model has no body 'nose'"), std::string::npos) << msg;
  EXPECT_NO_THROW(stylewalk::sim::checkPushBodies({stylewalk::sim::parsePush("t=1,f=2,body=r_forearm")}, model.get()));
}

TEST(Push, RetimeMovesTheLabelledPushOnly) {
  std::vector<stylewalk::sim::Push> pushes = {parsePush("t=10,f=50"), parsePush("t=20,f=68")};
  pushes[0].label = "A", pushes[1].label = "B";
  stylewalk::sim::retimePush(pushes, "B=20.7");
  EXPECT_DOUBLE_EQ(pushes[0].t_s, 10.0);
  EXPECT_DOUBLE_EQ(pushes[1].t_s, 20.7);
  EXPECT_NE(errorOf([&] { stylewalk::sim::retimePush(pushes, "C=3"); }).find("no push labelled 'C'"), std::string::npos);
  EXPECT_NE(errorOf([&] { stylewalk::sim::retimePush(pushes, "B=x"); }).find("must be a finite number"), std::string::npos);
  EXPECT_NE(errorOf([&] { stylewalk::sim::retimePush(pushes, "B"); }).find("expected LABEL=SECONDS"), std::string::npos);
  EXPECT_NE(errorOf([&] { stylewalk::sim::retimePush(pushes, "B=-1"); }).find(">= 0"), std::string::npos);
  EXPECT_DOUBLE_EQ(pushes[1].t_s, 20.7);
}
