#include <gtest/gtest.h>

#include <fstream>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/io/Timing.hpp"

namespace io = stylewalk::io;

namespace {
std::filesystem::path freshDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
}  // namespace

TEST(AtomicFile, NothingIsLeftWithoutCommit) {
  const auto d = freshDir("stylewalk_atomic");
  {
    io::AtomicFile f(d / "out.csv");
    f.stream() << "half";
  }
  EXPECT_TRUE(std::filesystem::is_empty(d));
  {
    io::AtomicFile f(d / "out.csv");
    f.stream() << "whole";
    EXPECT_FALSE(std::filesystem::exists(d / "out.csv"));
    f.commit();
  }
  EXPECT_TRUE(std::filesystem::exists(d / "out.csv"));
}

TEST(TickLog, RoundTrips) {
  const auto d = freshDir("stylewalk_log");
  {
    io::TickLog log(d / "log.csv", {"t", "x"});
    const double r1[] = {0.002, 1.0 / 3.0};
    const double r2[] = {0.004, -1e-12};
    log.row(r1);
    log.row(r2);
    log.commit();
  }
  const auto t = io::readLog(d / "log.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.column("x"), 1);
  EXPECT_NEAR(t.rows[0][1], 1.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.rows[1][1], -1e-12);
  EXPECT_THROW(t.column("y"), io::InputError);
}

TEST(TickLog, MalformedLogNamesTheLine) {
  const auto d = freshDir("stylewalk_badlog");
  std::ofstream(d / "log.csv") << "t,x\n0,1\n0.1,abc\n";
  try {
    io::readLog(d / "log.csv");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("log.csv:3"), std::string::npos) << e.what();
  }
}

TEST(TickLog, ThinnedReadKeepsTheColumnsAndRowsAsked) {
  const auto d = freshDir("stylewalk_thinlog");
  {
    io::TickLog log(d / "log.csv", {"t", "a", "b", "c"});
    for (int k = 0; k < 100; ++k) {
      const double r[] = {0.002 * k, 1.0 * k, 2.0 * k, 3.0 * k};
      log.row(r);
    }
    log.commit();
  }
  const auto t = io::readLog(d / "log.csv", {"c", "t"}, 0.02);  // every 10th row, the file's column order
  ASSERT_EQ(t.columns, (std::vector<std::string>{"t", "c"}));
  ASSERT_EQ(t.rows.size(), 10u);
  EXPECT_NEAR(t.rows[3][0], 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(t.rows[3][1], 90.0);
  EXPECT_THROW(io::readLog(d / "log.csv", {"t", "nope"}, 0.02), io::InputError);
  std::ofstream(d / "bad.csv") << "t,a\n0,1\n0.1\n";  // a short row is an error even when not kept
  EXPECT_THROW(io::readLog(d / "bad.csv", {"t"}, 1.0), io::InputError);
}

TEST(TimingStats, QuantilesAndDeadlineMisses) {
  io::TimingStats s(2.0);
  for (int i = 1; i <= 100; ++i) s.add(i * 0.1);  // 0.1 .. 10 ms
  const auto j = s.summary();
  EXPECT_EQ(j["calls"], 100);
  EXPECT_NEAR(j["median_ms"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(j["p99_ms"].get<double>(), 9.9, 1e-9);
  EXPECT_NEAR(j["max_ms"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["total_ms"].get<double>(), 505.0, 1e-9);  // 0.1 (1 + ... + 100)
  EXPECT_EQ(j["deadline_misses"], 80);
}
