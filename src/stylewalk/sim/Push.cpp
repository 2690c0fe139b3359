#include "stylewalk/sim/Push.hpp"

#include <charconv>
#include <cmath>
#include <map>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::sim {

namespace {
const std::map<std::string, double>& directions() {
  static const std::map<std::string, double> kDirections = {
      {"forward", 0}, {"left", 90}, {"backward", 180}, {"right", 270}};
  return kDirections;
}

// `where`: the spec as errors name it ("--push 'SPEC'")
double number(const std::string& where, const std::string& field, std::string_view text) {
  double v = 0;
  auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() || !std::isfinite(v)) {
    throw io::InputError(where + ": " + field + " must be a finite number, got '" + std::string(text) + "'");
  }
  return v;
}
}  // namespace

void retimePush(std::vector<Push>& pushes, std::string_view spec) {
  const std::string where = "--retime-push '" + std::string(spec) + "'";
  const size_t eq = spec.find('=');
  if (eq == std::string_view::npos || eq == 0) throw io::InputError(where + ": expected LABEL=SECONDS");
  const std::string label(spec.substr(0, eq));
  const double t = number(where, "the time", spec.substr(eq + 1));
  if (t < 0) throw io::InputError(where + ": the time must be >= 0");
  for (Push& p : pushes) {
    if (p.label != label) continue;
    p.t_s = t;
    return;
  }
  throw io::InputError(where + ": no push labelled '" + label + "' (label = \"...\" in [[pushes]])");
}

Push parsePush(std::string_view spec) {
  const auto& kDirections = directions();
  Push p;
  p.source = "--push '" + std::string(spec) + "'";
  const std::string& where = p.source;
  bool has_t = false, has_f = false;
  for (size_t start = 0; start <= spec.size();) {
    size_t end = spec.find(',', start);
    if (end == std::string_view::npos) end = spec.size();
    std::string_view item = spec.substr(start, end - start);
    start = end + 1;
    size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw io::InputError(where + ": expected key=value, got '" + std::string(item) + "'");
    }
    std::string key(item.substr(0, eq));
    std::string_view val = item.substr(eq + 1);
    if (key == "t") {
      p.t_s = number(where, key, val), has_t = true;
    } else if (key == "f") {
      p.force_n = number(where, key, val), has_f = true;
    } else if (key == "dur") {
      p.duration_s = number(where, key, val);
    } else if (key == "dir") {
      auto it = kDirections.find(std::string(val));
      p.dir_deg = it != kDirections.end() ? it->second : number(where, key, val);
    } else if (key == "body") {
      if (val.empty()) throw io::InputError(where + ": empty body");
      p.body = std::string(val);
    } else {
      throw io::InputError(where + ": unknown field '" + key + "' (expected t, f, dur, dir, body)");
    }
  }
  if (!has_t || !has_f) throw io::InputError(where + ": t and f are required");
  if (p.t_s < 0 || p.force_n < 0 || p.duration_s <= 0) {
    throw io::InputError(where + ": t and f must be >= 0 and dur > 0");
  }
  return p;
}

std::vector<Push> pushesFromConfig(io::Config& c) {
  std::vector<Push> pushes;
  const int n = c.tables("pushes");
  for (int i = 0; i < n; ++i) {
    const std::string k = "pushes[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& key, const std::string& what) {
      throw io::InputError("config " + c.origin() + ": key '" + k + "." + key + "': " + what);
    };
    Push p;
    for (const char* required : {"t", "force"})
      if (!c.contains(k + "." + required)) fail(required, "required (t and force are)");
    p.t_s = c.number(k + ".t", 0, 0, 1e6);
    p.force_n = c.number(k + ".force", 0, 0, 1e5);
    p.duration_s = c.number(k + ".duration", p.duration_s, 1e-3, 1e3);
    if (c.isNumber(k + ".dir")) {
      p.dir_deg = c.number(k + ".dir", p.dir_deg, -360, 360);
    } else {
      const std::string dir = c.string(k + ".dir", "left");
      const auto it = directions().find(dir);
      if (it == directions().end()) fail("dir", "must be forward, backward, left, right or degrees, got '" + dir + "'");
      p.dir_deg = it->second;
    }
    p.body = c.string(k + ".body", p.body);
    if (p.body.empty()) fail("body", "empty");
    p.label = c.string(k + ".label", "");
    p.source = "config " + c.origin() + ": key '" + k + ".body'";
    pushes.push_back(std::move(p));
  }
  return pushes;
}

void checkPushBodies(const std::vector<Push>& pushes, const mjModel* model) {
  for (const auto& p : pushes) {
    if (mj_name2id(model, mjOBJ_BODY, p.body.c_str()) >= 0) continue;
    std::string bodies;
    for (int b = 1; b < model->nbody; ++b) bodies += std::string(b > 1 ? ", " : "") + mj_id2name(model, mjOBJ_BODY, b);
    throw io::InputError((p.source.empty() ? std::string("push") : p.source) + ": the model has no body '" + p.body +
                         "' (bodies: " + bodies + ")");
  }
}

}  // namespace stylewalk::sim
