#pragma once
// The one log format of the project: CSV, one row per control tick, a header row of column names,
// SI units (see README "Outputs of a run"). Written atomically: log.csv appears only when the run finished.
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "stylewalk/io/Files.hpp"

namespace stylewalk::io {

class TickLog {
 public:
  TickLog(const std::filesystem::path& file, std::vector<std::string> columns);
  void row(std::span<const double> values);  // values.size() == columns().size()
  void commit() { file_.commit(); }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  AtomicFile file_;
  std::vector<std::string> columns_;
  std::string line_;
};

// Reads a log written by TickLog: the column names and the rows (for render, plots and tests).
struct LogTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // throws InputError when absent
};
LogTable readLog(const std::filesystem::path& file);
// The column names of a log (its header row); throws InputError when it cannot be read.
std::vector<std::string> logColumns(const std::filesystem::path& file);
// Streamed and thinned, for long logs: only `columns` (in the file's order; a missing one is an InputError) of
// the rows at least `min_dt` seconds of column `t` apart (the first row always), so that memory stays small
// whatever the log's length. Every row is still checked.
LogTable readLog(const std::filesystem::path& file, const std::vector<std::string>& columns, double min_dt);

}  // namespace stylewalk::io
