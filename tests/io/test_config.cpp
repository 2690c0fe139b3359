#include <gtest/gtest.h>

#include <fstream>

#include "stylewalk/io/Config.hpp"

using stylewalk::io::Config;
using stylewalk::io::InputError;

namespace {
std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ReadsTypedValuesAndDefaults) {
  Config c = Config::fromString("[plant]\nphysics_dt = 0.002\nseed = 3\n[x]\nflag = true\nname = \"a\"\n");
  EXPECT_DOUBLE_EQ(c.number("plant.physics_dt", 0.001, 0, 1), 0.002);
  EXPECT_EQ(c.integer("plant.seed", 1, 0, 10), 3);
  EXPECT_TRUE(c.boolean("x.flag", false));
  EXPECT_EQ(c.string("x.name", "b"), "a");
  EXPECT_DOUBLE_EQ(c.number("plant.absent", 0.5, 0, 1), 0.5);
  EXPECT_NO_THROW(c.rejectUnknown());
}

TEST(Config, IntegerIsAcceptedWhereANumberIsExpected) {
  Config c = Config::fromString("a = 2\n");
  EXPECT_DOUBLE_EQ(c.number("a", 0, 0, 5), 2.0);
}

TEST(Config, UnknownKeyIsNamed) {
  Config c = Config::fromString("[plant]\nphysics_dt = 0.001\nphysics_dtt = 0.001\n");
  c.number("plant.physics_dt", 0.001, 0, 1);
  EXPECT_NE(messageOf([&] { c.rejectUnknown(); }).find("unknown key 'plant.physics_dtt'"), std::string::npos);
}

TEST(Config, OutOfRangeAndWrongTypeAreNamed) {
  Config c = Config::fromString("[plant]\nphysics_dt = -1.0\nseed = \"x\"\n");
  EXPECT_NE(messageOf([&] { c.number("plant.physics_dt", 0.001, 1e-4, 0.01); }).find("plant.physics_dt"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { c.integer("plant.seed", 1, 0, 10); }).find("'plant.seed': expected an integer"),
            std::string::npos);
}

TEST(Config, MissingAndMalformedFiles) {
  EXPECT_NE(messageOf([] { Config::fromFile("/nonexistent/stylewalk.toml"); }).find("/nonexistent/stylewalk.toml"),
            std::string::npos);
  const auto f = std::filesystem::temp_directory_path() / "stylewalk_bad.toml";
  std::ofstream(f) << "[plant\nx = 1\n";
  const std::string msg = messageOf([&] { Config::fromFile(f); });
  EXPECT_NE(msg.find(f.string() + ":1"), std::string::npos) << msg;
}

TEST(Config, RelativePathsAreRelativeToTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_cfg";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "c.toml") << "[model]\npath = \"m/robot.xml\"\n";
  Config c = Config::fromFile(dir / "c.toml");
  EXPECT_EQ(c.path("model.path", "x"), std::filesystem::absolute(dir) / "m/robot.xml");
}

TEST(Config, ArraysOfTablesAreReadByIndex) {
  Config c = Config::fromString("[[pushes]]\nt = 1.0\n[[pushes]]\nt = 2.0\nbody = \"chest\"\n[x]\nv = [1, 2]\n");
  ASSERT_EQ(c.tables("pushes"), 2);
  EXPECT_DOUBLE_EQ(c.number("pushes[0].t", 0, 0, 10), 1.0);
  EXPECT_DOUBLE_EQ(c.number("pushes[1].t", 0, 0, 10), 2.0);
  EXPECT_TRUE(c.contains("pushes[1].body"));
  EXPECT_FALSE(c.contains("pushes[0].body"));
  EXPECT_TRUE(c.isNumber("pushes[0].t"));
  EXPECT_FALSE(c.isNumber("pushes[1].body"));
  EXPECT_EQ(c.tables("absent"), 0);
  // a table's key that nobody read is unknown, by its index
  EXPECT_NE(messageOf([&] { c.rejectUnknown(); }).find("unknown key 'pushes[1].body'"), std::string::npos);
  c.string("pushes[1].body", "");
  EXPECT_NE(messageOf([&] { c.rejectUnknown(); }).find("unknown key 'x.v'"), std::string::npos);
  EXPECT_NE(messageOf([&] { c.tables("x.v"); }).find("key 'x.v': expected an array of tables"), std::string::npos);
  EXPECT_NE(messageOf([&] { c.tables("x"); }).find("key 'x'"), std::string::npos);
}

TEST(Config, GroupsReadKeysRelativeToTheirPrefixAndErrorsNameTheWholeKey) {
  Config c = Config::fromString("[control.ik]\ncom_kp = 2.0\n[control]\nmeasured_tilt = true\nstray = 1\n");
  stylewalk::io::ConfigGroup control = c.group("control");
  stylewalk::io::ConfigGroup ik = control.group("ik");
  EXPECT_DOUBLE_EQ(ik.number("com_kp", 1.0, 0, 10), 2.0);
  EXPECT_TRUE(control.boolean("measured_tilt", false));
  EXPECT_TRUE(ik.contains("com_kp"));
  EXPECT_FALSE(ik.contains("measured_tilt"));
  EXPECT_EQ(ik.full("com_kp"), "control.ik.com_kp");
  EXPECT_NE(messageOf([&] { ik.number("com_kp", 1.0, 0, 1); }).find("'control.ik.com_kp'"), std::string::npos);
  // what the groups read counts as read; the key nobody read is still named
  EXPECT_NE(messageOf([&] { c.rejectUnknown(); }).find("'control.stray'"), std::string::npos);
}

// `extends`: the base file's keys, then the extending file's over them; each key's relative paths from the file
// that set it; unknown keys of either still named; a missing base or a cycle is bad input.
TEST(Config, ExtendsLaysAFileOverAnother) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / "stylewalk_config_extends";
  fs::remove_all(d);
  fs::create_directories(d / "base");
  std::ofstream(d / "base" / "b.toml") << "[a]\nx = 1.0\ny = 2.0\nfile = \"data.txt\"\n[a.deep]\nz = 5.0\n"
                                       << "[[pushes]]\nt = 1.0\n[[pushes]]\nt = 2.0\n";
  std::ofstream(d / "top.toml") << "extends = \"base/b.toml\"\n[a]\ny = 3.0\nother = \"mine.txt\"\n[a.deep]\nw = 6.0\n";
  Config c = Config::fromFile(d / "top.toml");
  EXPECT_EQ(c.number("a.x", 0, -10, 10), 1.0);  // the base's
  EXPECT_EQ(c.number("a.y", 0, -10, 10), 3.0);  // the top's over it
  EXPECT_EQ(c.number("a.deep.z", 0, -10, 10), 5.0);
  EXPECT_EQ(c.number("a.deep.w", 0, -10, 10), 6.0);
  EXPECT_EQ(c.path("a.file", ""), fs::absolute(d / "base" / "data.txt"));
  EXPECT_EQ(c.path("a.other", ""), fs::absolute(d / "mine.txt"));
  EXPECT_EQ(c.tables("pushes"), 2);
  for (int i = 0; i < 2; ++i) c.number("pushes[" + std::to_string(i) + "].t", 0, 0, 10);
  EXPECT_NO_THROW(c.rejectUnknown());
  std::ofstream(d / "typo.toml") << "extends = \"base/b.toml\"\n[a]\nyy = 3.0\n";
  Config t = Config::fromFile(d / "typo.toml");
  for (const char* k : {"a.x", "a.y", "a.deep.z"}) t.number(k, 0, -10, 10);
  t.path("a.file", "");
  t.tables("pushes");
  for (int i = 0; i < 2; ++i) t.number("pushes[" + std::to_string(i) + "].t", 0, 0, 10);
  EXPECT_NE(messageOf([&] { t.rejectUnknown(); }).find("'a.yy'"), std::string::npos);  // the extending file's typo
  std::ofstream(d / "missing.toml") << "extends = \"nowhere.toml\"\n";
  EXPECT_NE(messageOf([&] { Config::fromFile(d / "missing.toml"); }).find("nowhere.toml"), std::string::npos);
  std::ofstream(d / "loop.toml") << "extends = \"loop.toml\"\n";
  EXPECT_NE(messageOf([&] { Config::fromFile(d / "loop.toml"); }).find("extends"), std::string::npos);
  // a list: each file over the ones before it
  std::ofstream(d / "more.toml") << "[a]\nx = 7.0\nother = \"theirs.txt\"\n";
  std::ofstream(d / "base" / "list.toml") << "extends = [\"b.toml\", \"../more.toml\"]\n[a.deep]\nz = 9.0\n";
  Config l = Config::fromFile(d / "base" / "list.toml");
  EXPECT_EQ(l.number("a.x", 0, -10, 10), 7.0);
  EXPECT_EQ(l.number("a.y", 0, -10, 10), 2.0);
  EXPECT_EQ(l.number("a.deep.z", 0, -10, 10), 9.0);
  EXPECT_EQ(l.path("a.other", ""), fs::absolute(d / "theirs.txt"));
  EXPECT_EQ(l.path("a.file", ""), fs::absolute(d / "base" / "data.txt"));
  std::ofstream(d / "nopush.toml") << "extends = \"base/b.toml\"\npushes = []\n";
  EXPECT_EQ(Config::fromFile(d / "nopush.toml").tables("pushes"), 0);  // an empty array drops the base's
  std::ofstream(d / "bad.toml") << "extends = 3\n";
  EXPECT_NE(messageOf([&] { Config::fromFile(d / "bad.toml"); }).find("'extends'"), std::string::npos);
  fs::remove_all(d);
}
