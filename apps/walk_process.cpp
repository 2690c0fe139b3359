#include "walk_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "stylewalk/io/Files.hpp"

extern char** environ;

namespace stylewalk::apps {

namespace {

std::array<std::atomic<pid_t>, kMaxWalkSlots> g_children{};  // the walk each slot runs now (0: none)

extern "C" void onWalksSignal(int signal) {
  for (auto& pid : g_children)
    if (const pid_t p = pid.load(); p > 0) kill(p, signal);
  io::removeTemporaryFiles();
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

}  // namespace

std::string selfExecutable() {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw std::runtime_error("cannot find this program's own executable");
  return std::string(buf.data(), static_cast<size_t>(n));
}

int runWalk(const std::string& exe, const std::vector<std::string>& args, const std::filesystem::path& dir, int slot) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> argv = {exe, "walk"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& s : argv) c.push_back(s.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (dir / "walk.txt").string();
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, c[0], &actions, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  g_children.at(static_cast<size_t>(slot)) = pid;
  int status = 0;
  waitpid(pid, &status, 0);
  g_children[static_cast<size_t>(slot)] = 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void endWalksOnSignal() {
  std::signal(SIGINT, onWalksSignal);
  std::signal(SIGTERM, onWalksSignal);
}

std::string argNumber(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

}  // namespace stylewalk::apps
