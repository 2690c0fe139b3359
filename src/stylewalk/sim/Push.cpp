#include "stylewalk/sim/Push.hpp"

#include <charconv>
#include <map>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::sim {

namespace {
double number(std::string_view spec, const std::string& field, std::string_view text) {
  double v = 0;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) {
    throw io::InputError("--push '" + std::string(spec) + "': " + field + " must be a number, got '" +
                         std::string(text) + "'");
  }
  return v;
}
}  // namespace

Push parsePush(std::string_view spec) {
  static const std::map<std::string, double> kDirections = {
      {"forward", 0}, {"left", 90}, {"backward", 180}, {"right", 270}};
  Push p;
  bool has_t = false, has_f = false;
  for (size_t start = 0; start <= spec.size();) {
    size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    std::string_view item = spec.substr(start, end - start);
    start = end + 1;
    size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw io::InputError("--push '" + std::string(spec) + "': expected key=value, got '" + std::string(item) + "'");
    }
    std::string key(item.substr(0, eq));
    std::string_view val = item.substr(eq + 1);
    if (key == "t") {
      p.t_s = number(spec, key, val), has_t = true;
    } else if (key == "f") {
      p.force_n = number(spec, key, val), has_f = true;
    } else if (key == "dur") {
      p.duration_s = number(spec, key, val);
    } else if (key == "dir") {
      auto it = kDirections.find(std::string(val));
      p.dir_deg = it != kDirections.end() ? it->second : number(spec, key, val);
    } else if (key == "body") {
      if (val.empty()) throw io::InputError("--push '" + std::string(spec) + "': empty body");
      p.body = std::string(val);
    } else {
      throw io::InputError("--push '" + std::string(spec) + "': unknown field '" + key +
                           "' (expected t, f, dur, dir, body)");
    }
  }
  if (!has_t || !has_f) throw io::InputError("--push '" + std::string(spec) + "': t and f are required");
  if (p.t_s < 0 || p.force_n < 0 || p.duration_s <= 0) {
    throw io::InputError("--push '" + std::string(spec) + "': t and f must be >= 0 and dur > 0");
  }
  return p;
}

}  // namespace stylewalk::sim
