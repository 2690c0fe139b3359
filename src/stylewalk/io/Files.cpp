#include "stylewalk/io/Files.hpp"

#include <unistd.h>

#include <atomic>
#include <cstring>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::io {

namespace {
// The open temporary files, in fixed storage a signal handler can read: a slot is free (0), being filled (1)
// or holds a path (2). A path that does not fit, or a 65th open file, is only left out of the clean-up.
constexpr int kSlots = 64;
constexpr size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
Slot g_slots[kSlots];

int registerTemporary(const std::filesystem::path& file) {
  const std::string s = file.string();
  if (s.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int free = 0;
    if (!g_slots[i].state.compare_exchange_strong(free, 1)) continue;
    std::memcpy(g_slots[i].path, s.c_str(), s.size() + 1);
    g_slots[i].state = 2;
    return i;
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot >= 0) g_slots[slot].state = 0;
}
}  // namespace

void removeTemporaryFiles() noexcept {
  for (auto& slot : g_slots)
    if (slot.state.load() == 2) ::unlink(slot.path);
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  tmp_ = target_;
  tmp_ += ".tmp";
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError("cannot write " + tmp_.string());
  slot_ = registerTemporary(tmp_);
}

AtomicFile::~AtomicFile() {
  unregisterTemporary(slot_);
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + tmp_.string());
  out_.close();
  unregisterTemporary(slot_);
  slot_ = -1;
  std::filesystem::rename(tmp_, target_);
  committed_ = true;
}

void writeFileAtomically(const std::filesystem::path& target, const std::string& content) {
  AtomicFile f(target);
  f.stream() << content;
  f.commit();
}

void ensureDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError("cannot create output directory " + dir.string() + (ec ? ": " + ec.message() : ""));
  }
}

}  // namespace stylewalk::io
