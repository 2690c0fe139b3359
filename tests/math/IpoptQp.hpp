#pragma once
// Ipopt (MUMPS) as an independent oracle for dense QPs in the tests and the benchmark.
#include "stylewalk/math/QpSolver.hpp"

namespace stylewalk::test {

struct IpoptQpResult {
  bool solved = false;  // Ipopt reported success
  bool infeasible = false;
  Eigen::VectorXd x;
  double objective = 0;
};

IpoptQpResult solveWithIpopt(const math::QpProblem& p, double tol = 1e-10);

}  // namespace stylewalk::test
