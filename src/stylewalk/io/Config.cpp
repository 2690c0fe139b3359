#include "stylewalk/io/Config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace stylewalk::io {

namespace {

constexpr int kMaxExtends = 8;  // a chain of files each extending the next; deeper is taken for a cycle

// `top` laid over `base`: a table merges key by key, anything else (a value, an array of tables) replaces. Every
// leaf taken from `top` is recorded in `from_top` by its dotted key (its relative paths are `top`'s file's).
void overlay(toml::table& base, const toml::table& top, const std::string& prefix, std::set<std::string>& from_top) {
  for (const auto& [k, v] : top) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* t = v.as_table()) {
      if (auto* b = base[k].as_table()) {
        overlay(*b, *t, key, from_top);
        continue;
      }
      base.insert_or_assign(k, toml::table{});
      overlay(*base[k].as_table(), *t, key, from_top);
      continue;
    }
    base.insert_or_assign(k, v);
    from_top.insert(key);
  }
}

}  // namespace

Config Config::fromFile(const std::filesystem::path& file) { return fromFile(file, 0); }

Config Config::fromFile(const std::filesystem::path& file, int depth) {
  if (!std::filesystem::is_regular_file(file)) throw InputError("config file not found: " + file.string());
  if (depth > kMaxExtends) throw InputError("config " + file.string() + ": 'extends' nested deeper than 8 files (a cycle?)");
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "config " << file.string() << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
  const auto dir = std::filesystem::absolute(file).parent_path();
  const toml::node* extends = table.get("extends");
  if (!extends) {
    Config c;
    c.table_ = std::move(table);
    c.origin_ = file.string();
    c.dir_ = dir;
    return c;
  }
  std::vector<std::filesystem::path> bases;  // one file, or several laid over each other in order
  const toml::array* list = extends->as_array();
  if (extends->is_string()) bases.push_back((dir / *extends->value<std::string>()).lexically_normal());
  for (size_t i = 0; list && i < list->size(); ++i)
    if (const auto f = (*list)[i].value<std::string>()) bases.push_back((dir / *f).lexically_normal());
  if (bases.empty() || (list && bases.size() != list->size()))
    throw InputError("config " + file.string() + ": key 'extends': expected a file or a list of files");
  Config c = fromFile(bases.front(), depth + 1);  // the base's keys, their paths relative to the base
  std::string names = bases.front().string();
  for (size_t i = 1; i < bases.size(); ++i) {
    Config next = fromFile(bases[i], depth + 1);
    c.layOver(next.table_, next.dir_, next.key_dir_);
    names += ", " + bases[i].string();
  }
  table.erase("extends");
  c.layOver(table, dir, {});
  c.origin_ = file.string() + " (extends " + names + ")";
  return c;
}

void Config::layOver(const toml::table& top, const std::filesystem::path& top_dir,
                     const std::map<std::string, std::filesystem::path>& top_key_dirs) {
  std::set<std::string> from_top;
  overlay(table_, top, "", from_top);
  for (const auto& k : from_top) {
    const auto own = top_key_dirs.find(k);
    key_dir_[k] = own != top_key_dirs.end() ? own->second : top_dir;
  }
}

Config Config::fromString(std::string_view text, std::string origin) {
  Config c;
  try {
    c.table_ = toml::parse(text);
  } catch (const toml::parse_error& e) {
    throw InputError("config " + origin + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  c.origin_ = std::move(origin);
  c.dir_ = std::filesystem::current_path();
  return c;
}

void Config::differ(const std::string& key, const std::string& file, const std::string& code) {
  std::string line = key;
  line.append(": file ").append(file).append(", code ").append(code);
  differing_.push_back(std::move(line));
}

namespace {
template <class T>
std::string text(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

void Config::fail(const std::string& key, const std::string& what) const {
  throw InputError("config " + origin_ + ": key '" + key + "': " + what);
}

const toml::node* Config::find(const std::string& key) {
  used_.insert(key);
  return table_.at_path(key).node();
}

double Config::number(const std::string& key, double def, double lo, double hi) {
  const toml::node* n = find(key);
  double v = def;
  if (n) {
    if (auto d = n->value<double>(); d && (n->is_floating_point() || n->is_integer())) {
      v = *d;
    } else {
      fail(key, "expected a number");
    }
    if (std::abs(v - def) > 1e-12 * std::max(std::abs(v), std::abs(def))) differ(key, text(v), text(def));
  }
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "value " << v << " outside [" << lo << ", " << hi << "]";
    fail(key, os.str());
  }
  return v;
}

int Config::integer(const std::string& key, int def, int lo, int hi) {
  const toml::node* n = find(key);
  long long v = def;
  if (n) {
    if (!n->is_integer()) fail(key, "expected an integer");
    v = *n->value<long long>();
    if (v != def) differ(key, text(v), text(def));
  }
  if (v < lo || v > hi) {
    fail(key, "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

bool Config::boolean(const std::string& key, bool def) {
  const toml::node* n = find(key);
  if (!n) return def;
  if (!n->is_boolean()) fail(key, "expected true or false");
  if (*n->value<bool>() != def) differ(key, text(*n->value<bool>()), text(def));
  return *n->value<bool>();
}

std::string Config::string(const std::string& key, const std::string& def) {
  const toml::node* n = find(key);
  if (!n) return def;
  if (!n->is_string()) fail(key, "expected a string");
  if (*n->value<std::string>() != def) differ(key, *n->value<std::string>(), def);
  return *n->value<std::string>();
}

std::filesystem::path Config::path(const std::string& key, const std::filesystem::path& def) {
  const toml::node* n = find(key);
  if (!n) return def;
  if (!n->is_string()) fail(key, "expected a string");
  const std::filesystem::path p = *n->value<std::string>();
  if (p.empty()) return p;  // "": none
  const auto own = key_dir_.find(key);  // a key of an extending file: relative to that file
  const std::filesystem::path resolved = p.is_absolute() ? p : (own != key_dir_.end() ? own->second : dir_) / p;
  if (!def.empty() && resolved.lexically_normal() != def.lexically_normal()) differ(key, resolved.string(), def.string());
  return resolved;
}

int Config::tables(const std::string& key) {
  const toml::node* n = find(key);
  if (!n) return 0;
  const toml::array* a = n->as_array();
  // `key = []`: none (a file that extends another drops the other's tables)
  if (!a || (!a->empty() && !a->is_array_of_tables())) fail(key, "expected an array of tables ([[" + key + "]])");
  return static_cast<int>(a->size());
}

bool Config::contains(const std::string& key) const { return table_.at_path(key).node() != nullptr; }

bool Config::isNumber(const std::string& key) const {
  const toml::node* n = table_.at_path(key).node();
  return n && (n->is_integer() || n->is_floating_point());
}

ConfigGroup Config::group(const std::string& prefix) { return {*this, prefix}; }

namespace {
void collectLeaves(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : t) {
    std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      collectLeaves(*sub, key, out);
    } else if (const auto* a = v.as_array(); a && !a->empty() && a->is_array_of_tables()) {
      for (size_t i = 0; i < a->size(); ++i) collectLeaves(*a->get(i)->as_table(), key + "[" + std::to_string(i) + "]", out);
    } else {
      out.push_back(key);
    }
  }
}
}  // namespace

void Config::rejectUnknown() const {
  std::vector<std::string> leaves;
  collectLeaves(table_, "", leaves);
  for (const auto& k : leaves) {
    if (!used_.count(k)) throw InputError("config " + origin_ + ": unknown key '" + k + "'");
  }
}

}  // namespace stylewalk::io
