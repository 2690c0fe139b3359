#pragma once
// One configuration format for the whole project: TOML. A Config is read once, each block pulls its
// own keys (with defaults and a valid range), and rejectUnknown() then fails on any key nobody asked for,
// so a typo can never be silently ignored.
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace stylewalk::io {

// Bad input (config, file, option): the message names the key or file; the CLI exits non-zero.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ConfigGroup;

class Config {
 public:
  Config() = default;  // empty: every getter returns its default
  // A file may start with `extends = "OTHER.toml"` or `extends = ["A.toml", "B.toml"]` (relative to it): the
  // other files' keys (B's over A's), then this file's over them (a table merges key by key; a value or an array
  // of tables replaces). Each key's relative paths stay relative to the file that set it.
  static Config fromFile(const std::filesystem::path& file);
  static Config fromString(std::string_view toml_text, std::string origin = "<string>");

  // Dotted keys, e.g. "plant.noise.encoder_std"; a table of an array of tables by its index, e.g.
  // "pushes[1].t" (see tables()). Values outside [lo, hi] are rejected.
  double number(const std::string& key, double def, double lo, double hi);
  int integer(const std::string& key, int def, int lo, int hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def);
  // A path; relative values are taken relative to the config file's folder; "" gives an empty path (none).
  std::filesystem::path path(const std::string& key, const std::filesystem::path& def);

  // Number of tables in the array of tables at `key` ([[key]] in the file; 0 if absent); each is then read
  // as key[i].name. Throws InputError naming the key if it is something else.
  int tables(const std::string& key);
  bool contains(const std::string& key) const;  // the key is set (marks nothing as read)
  bool isNumber(const std::string& key) const;  // the key is set to an integer or a floating-point number
  // Throws InputError naming the first key that no getter read.
  void rejectUnknown() const;
  // "key: file V, code D" for every key read so far whose value in the file differs from the default its getter
  // was given (paths not compared): read config/default.toml with every block, and this lists where the file's
  // documented defaults and the code's disagree.
  const std::vector<std::string>& differingDefaults() const { return differing_; }
  const std::string& origin() const { return origin_; }
  // The keys under `prefix` (e.g. "control.ik"), read by their names relative to it: each block reads its own
  // group, and the block that owns it says which.
  ConfigGroup group(const std::string& prefix);

 private:
  static Config fromFile(const std::filesystem::path& file, int depth);
  // `top` (a file's table, its folder, its own keys' folders) laid over this one's keys
  void layOver(const toml::table& top, const std::filesystem::path& top_dir,
               const std::map<std::string, std::filesystem::path>& top_key_dirs);
  const toml::node* find(const std::string& key);
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  void differ(const std::string& key, const std::string& file, const std::string& code);

  toml::table table_;
  std::string origin_ = "<defaults>";
  std::filesystem::path dir_;
  std::map<std::string, std::filesystem::path> key_dir_;  // keys set by an extending file: that file's folder
  std::set<std::string> used_;
  std::vector<std::string> differing_;
};

// A view of the keys under one prefix: the same getters as Config, with names relative to the prefix (errors and
// rejectUnknown() still name the whole key).
class ConfigGroup {
 public:
  ConfigGroup(Config& c, std::string prefix) : c_(&c), prefix_(std::move(prefix)) {}
  double number(const std::string& key, double def, double lo, double hi) { return c_->number(full(key), def, lo, hi); }
  int integer(const std::string& key, int def, int lo, int hi) { return c_->integer(full(key), def, lo, hi); }
  bool boolean(const std::string& key, bool def) { return c_->boolean(full(key), def); }
  std::string string(const std::string& key, const std::string& def) { return c_->string(full(key), def); }
  std::filesystem::path path(const std::string& key, const std::filesystem::path& def) { return c_->path(full(key), def); }
  int tables(const std::string& key) { return c_->tables(full(key)); }
  bool contains(const std::string& key) const { return c_->contains(full(key)); }
  ConfigGroup group(const std::string& sub) const { return {*c_, full(sub)}; }
  std::string full(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const std::string& origin() const { return c_->origin(); }

 private:
  Config* c_;
  std::string prefix_;
};

}  // namespace stylewalk::io
