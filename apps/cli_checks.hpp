#pragma once
// Checks shared by the subcommands' options.
#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

// A number that is neither NaN nor infinite: CLI11's range checks let NaN through, and a NaN duration would run.
inline const CLI::Validator kFinite(
    [](std::string& text) {
      double v = 0;
      if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v)) return "must be a finite number, got " + text;
      return std::string();
    },
    "", "FINITE");

// A simulated or generated time, s: finite, at most a day (beyond, the tick count overflows long before the
// output would fit on a disk).
inline constexpr double kMaxDuration = 86400;
inline const CLI::Validator kDuration = kFinite & CLI::Range(0.0, kMaxDuration);

// The command as typed, for the provenance of what it writes.
inline std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}
