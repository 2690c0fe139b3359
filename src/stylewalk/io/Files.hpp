#pragma once
// Atomic outputs: everything is written to "<name>.tmp" and renamed on commit(), so a failed or
// interrupted run never leaves a file that looks complete.
#include <filesystem>
#include <fstream>
#include <string>

namespace stylewalk::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
  int slot_ = -1;  // in the registry of temporary files that removeTemporaryFiles() knows
};

// Removes every open AtomicFile's temporary file. Async-signal-safe: a SIGINT or SIGTERM handler calls it
// before the process ends, so that an interrupted run leaves no "<name>.tmp" behind.
void removeTemporaryFiles() noexcept;

void writeFileAtomically(const std::filesystem::path& target, const std::string& content);
// Creates DIR (and parents) or throws InputError naming it.
void ensureDirectory(const std::filesystem::path& dir);

}  // namespace stylewalk::io
