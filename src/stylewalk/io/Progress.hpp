#pragma once
// A one-line progress bar on a terminal stream ("\r[#####     ] 12/247 name"), redrawn at most every 100 ms
// and at the end; nullptr stream: silent. Thread-safe.
#include <algorithm>
#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

namespace stylewalk::io {

class ProgressBar {
 public:
  ProgressBar(std::ostream* os, std::string label, int total) : os_(os), label_(std::move(label)), total_(total) {}

  void update(int done, const std::string& note) { draw(done, note, done >= total_); }
  // Draws `done` of the total and ends the line, also when the work stopped short (a fall, an interruption).
  void finish(int done, const std::string& note) { draw(done, note, true); }

 private:
  void draw(int done, const std::string& note, bool last) {
    if (!os_) return;
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (!last && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const int width = 30, full = total_ > 0 ? width * std::clamp(done, 0, total_) / total_ : width;
    const std::string tail = note.size() > kNote ? note.substr(note.size() - kNote) : note;  // the name's end
    *os_ << "\r" << label_ << " [" << std::string(full, '#') << std::string(width - full, ' ') << "] " << done << "/"
         << total_ << " " << tail << std::string(kNote - tail.size(), ' ') << (last ? "\n" : "") << std::flush;
  }

  static constexpr size_t kNote = 48;  // characters of the note shown
  std::ostream* os_;
  std::string label_;
  int total_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace stylewalk::io
