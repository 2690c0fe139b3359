// config/default.toml documents every key with its default; the code has the same defaults in its Params
// structs. Read with every block, the file must agree with the code everywhere.
#include <gtest/gtest.h>

#include "../../apps/config_keys.hpp"

namespace io = stylewalk::io;

TEST(ConfigKeys, DefaultTomlAgreesWithTheCodesDefaults) {
  auto c = io::Config::fromFile(std::filesystem::path(STYLEWALK_ROOT) / "config" / "default.toml");
  acceptEveryKey(c);
  c.rejectUnknown();  // every key of the file is read by some block
  std::string all;
  for (const auto& d : c.differingDefaults()) all += d + "\n";
  EXPECT_TRUE(c.differingDefaults().empty()) << all;
}

TEST(ConfigKeys, ADifferingValueIsListed) {
  auto c = io::Config::fromString("[a]\nx = 2.0\ny = 3\nz = true\nw = \"b\"\nv = 1.0\n");
  c.number("a.x", 1.0, 0, 10);
  c.integer("a.y", 3, 0, 10);
  c.boolean("a.z", false);
  c.string("a.w", "a");
  c.number("a.v", 1.0, 0, 10);
  ASSERT_EQ(c.differingDefaults().size(), 3u);
  EXPECT_EQ(c.differingDefaults()[0], "a.x: file 2, code 1");
  EXPECT_EQ(c.differingDefaults()[1], "a.z: file 1, code 0");
  EXPECT_EQ(c.differingDefaults()[2], "a.w: file b, code a");
}
