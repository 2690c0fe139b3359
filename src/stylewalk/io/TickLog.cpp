#include "stylewalk/io/TickLog.hpp"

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

LogTable readLog(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot read log " + file.string());
  LogTable t;
  std::string line;
  if (!std::getline(in, line)) throw InputError("log " + file.string() + " is empty");
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  for (size_t lineno = 2; std::getline(in, line); ++lineno) {
    std::vector<double> r;
    r.reserve(t.columns.size());
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end) {
      double v;
      auto res = std::from_chars(p, end, v);
      if (res.ec != std::errc()) {
        throw InputError("log " + file.string() + ":" + std::to_string(lineno) + ": expected a number");
      }
      r.push_back(v);
      p = res.ptr;
      if (p < end && *p == ',') ++p;
    }
    if (r.size() != t.columns.size()) {
      throw InputError("log " + file.string() + ":" + std::to_string(lineno) + ": expected " +
                       std::to_string(t.columns.size()) + " values, got " + std::to_string(r.size()));
    }
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace stylewalk::io
