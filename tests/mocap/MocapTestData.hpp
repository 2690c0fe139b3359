#pragma once
// Where the tests find the mocap: env STYLEWALK_MOCAP, default ../shared/mocap next to the project. Absent:
// the test is skipped with that reason, except under CI=true, where it fails.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

namespace stylewalk::mocap::test {

inline std::filesystem::path mocapDir() {
  const char* env = std::getenv("STYLEWALK_MOCAP");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path(STYLEWALK_ROOT_DIR "/../shared/mocap");
}

inline bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Use as: REQUIRE_MOCAP(); at the top of a test.
#define REQUIRE_MOCAP()                                                                          \
  do {                                                                                           \
    const auto dir_ = ::stylewalk::mocap::test::mocapDir();                                      \
    if (!std::filesystem::is_directory(dir_)) {                                                  \
      if (::stylewalk::mocap::test::inCi()) FAIL() << "mocap folder not found: " << dir_ << " (CI=true)"; \
      GTEST_SKIP() << "mocap folder not found: " << dir_ << " (set STYLEWALK_MOCAP)";           \
    }                                                                                            \
  } while (0)

inline std::filesystem::path clip(const std::string& rel) { return mocapDir() / rel; }

inline const char* kBandaiWalk = "bandai_namco_CC-BY-NC-4.0/dataset-2/dataset-2_walk_normal_005.bvh";
inline const char* kStyleWalk = "100style_neutral_CC-BY-4.0/Neutral_FW.bvh";

#ifdef STYLEWALK_BINARY
// Runs the stylewalk binary; exit status and the combined output (kept in `log`).
inline std::pair<int, std::string> runStylewalk(const std::string& args, const std::filesystem::path& log) {
  const int st = std::system((std::string(STYLEWALK_BINARY) + " " + args + " >" + log.string() + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}
#endif

}  // namespace stylewalk::mocap::test
