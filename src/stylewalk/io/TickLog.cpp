#include "stylewalk/io/TickLog.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::io {

TickLog::TickLog(const std::filesystem::path& file, std::vector<std::string> columns)
    : file_(file), columns_(std::move(columns)) {
  for (size_t i = 0; i < columns_.size(); ++i) file_.stream() << (i ? "," : "") << columns_[i];
  file_.stream() << '\n';
  line_.reserve(columns_.size() * 16);
}

void TickLog::row(std::span<const double> values) {
  if (values.size() != columns_.size()) throw std::logic_error("TickLog::row: wrong number of values");
  line_.clear();
  char buf[32];
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line_.push_back(',');
    auto res = std::to_chars(buf, buf + sizeof buf, values[i], std::chars_format::general, 9);
    line_.append(buf, res.ptr);
  }
  line_.push_back('\n');
  file_.stream() << line_;
}

int LogTable::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  throw InputError("log has no column '" + name + "'");
}

namespace {

// Parses one CSV row of numbers into r (cleared first).
void parseRow(const std::string& line, std::vector<double>& r, const std::filesystem::path& file, size_t lineno,
              size_t expected) {
  r.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    double v;
    auto res = std::from_chars(p, end, v);
    if (res.ec != std::errc()) throw InputError("log " + file.string() + ":" + std::to_string(lineno) + ": expected a number");
    r.push_back(v);
    p = res.ptr;
    if (p < end && *p == ',') ++p;
  }
  if (r.size() != expected) {
    throw InputError("log " + file.string() + ":" + std::to_string(lineno) + ": expected " + std::to_string(expected) +
                     " values, got " + std::to_string(r.size()));
  }
}

std::vector<std::string> splitHeader(const std::string& line) {
  std::vector<std::string> columns;
  std::stringstream names(line);
  for (std::string c; std::getline(names, c, ',');) columns.push_back(c);
  return columns;
}

// Streams the log: `header(columns)` once, then `row(values)` for every row.
template <typename Header, typename Row>
void streamLog(const std::filesystem::path& file, Header header, Row row) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot read log " + file.string());
  std::string line;
  if (!std::getline(in, line)) throw InputError("log " + file.string() + " is empty");
  const std::vector<std::string> columns = splitHeader(line);
  header(columns);
  std::vector<double> r;
  r.reserve(columns.size());
  for (size_t lineno = 2; std::getline(in, line); ++lineno) {
    parseRow(line, r, file, lineno, columns.size());
    row(r);
  }
}

}  // namespace

LogTable readLog(const std::filesystem::path& file) {
  LogTable t;
  streamLog(file, [&](const std::vector<std::string>& c) { t.columns = c; },
            [&](const std::vector<double>& r) { t.rows.push_back(r); });
  return t;
}

LogTable readLog(const std::filesystem::path& file, const std::vector<std::string>& columns, double min_dt) {
  LogTable t;
  std::vector<size_t> index;
  size_t time = 0;
  double last = -1e300;
  const auto header = [&](const std::vector<std::string>& all) {
    for (const auto& c : columns)
      if (std::find(all.begin(), all.end(), c) == all.end()) throw InputError("log " + file.string() + " has no column '" + c + "'");
    const auto t_column = std::find(all.begin(), all.end(), "t");
    if (t_column == all.end()) throw InputError("log " + file.string() + " has no column 't'");
    time = static_cast<size_t>(t_column - all.begin());
    for (size_t i = 0; i < all.size(); ++i) {
      if (std::find(columns.begin(), columns.end(), all[i]) == columns.end()) continue;
      index.push_back(i);
      t.columns.push_back(all[i]);
    }
  };
  const auto row = [&](const std::vector<double>& r) {
    if (r[time] < last + min_dt - 1e-9) return;
    last = r[time];
    std::vector<double> kept;
    kept.reserve(index.size());
    for (size_t i : index) kept.push_back(r[i]);
    t.rows.push_back(std::move(kept));
  };
  streamLog(file, header, row);
  return t;
}

std::vector<std::string> logColumns(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(file.string() + ": cannot read the log's header");
  return splitHeader(line);
}

}  // namespace stylewalk::io
