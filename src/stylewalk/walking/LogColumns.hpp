#pragma once
// The two sinks of a log's (name, value) column list (Walking::logFields, the runner's rowFields): one collects
// the names once, the other writes the values of a tick, so the names and the values cannot drift apart.
#include <algorithm>
#include <string>
#include <vector>

#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::walking {

struct ColumnNames {
  std::vector<std::string>& names;
  void field(const char* name, double) const { names.emplace_back(name); }
  void joints(const char* prefix, const robot::JointVector&) const {
    for (const auto joint : robot::kJointNames) names.push_back(prefix + std::string(joint));
  }
};

struct ColumnValues {
  double* out;  // advanced past every value written
  void field(const char*, double value) { *out++ = value; }
  void joints(const char*, const robot::JointVector& q) { out = std::copy(q.data(), q.data() + robot::kJoints, out); }
};

}  // namespace stylewalk::walking
