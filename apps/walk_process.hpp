#pragma once
// `stylewalk walk` as a child process of this program: the commands that run many walks (sweep, style-eval) run
// each in its own process, so that one walk's crash or fall costs that walk only, and walks run in parallel.
#include <filesystem>
#include <string>
#include <vector>

namespace stylewalk::apps {

inline constexpr int kMaxWalkSlots = 1024;

// This program's own executable (the walks' executable).
std::string selfExecutable();

// Runs `EXE walk ARGS` as the child of walk slot `slot` (< kMaxWalkSlots), its output to DIR/walk.txt, and
// returns its exit status (128 + the signal when a signal ended it).
int runWalk(const std::string& exe, const std::vector<std::string>& args, const std::filesystem::path& dir, int slot);

// From now on SIGINT and SIGTERM end the running walks too, remove this process's temporary files and then end
// it: an orphaned walk would go on writing into a folder that a rerun uses.
void endWalksOnSignal();

// A number as a short, exact argument ("0.2", "68").
std::string argNumber(double v);

}  // namespace stylewalk::apps
