#include "IpoptQp.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

namespace stylewalk::test {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class QpNlp : public Ipopt::TNLP {
 public:
  QpNlp(const math::QpProblem& p, IpoptQpResult& out) : p_(p), out_(out) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.H.rows();
    m = p_.A.rows() + p_.C.rows();
    nnz_jac = m * n;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = std::isfinite(p_.lower[i]) ? p_.lower[i] : -2e19;
      xu[i] = std::isfinite(p_.upper[i]) ? p_.upper[i] : 2e19;
    }
    const Index me = p_.A.rows();
    for (Index i = 0; i < me; ++i) gl[i] = gu[i] = p_.b[i];
    for (Index i = me; i < m; ++i) gl[i] = -2e19, gu[i] = p_.d[i - me];
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = 0;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    f = 0.5 * v.dot(p_.H * v) + p_.g.dot(v);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n) = p_.H * Eigen::Map<const Eigen::VectorXd>(x, n) + p_.g;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    const Index me = p_.A.rows();
    Eigen::Map<Eigen::VectorXd> out(g, m);
    out.head(me) = p_.A * v;
    out.tail(m - me) = p_.C * v;
    return true;
  }
  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
    const Index me = p_.A.rows();
    for (Index r = 0, k = 0; r < m; ++r)
      for (Index c = 0; c < n; ++c, ++k) {
        if (values) {
          values[k] = r < me ? p_.A(r, c) : p_.C(r - me, c);
        } else {
          iRow[k] = r, jCol[k] = c;
        }
      }
    return true;
  }
  bool eval_h(Index n, const Number*, bool, Number sigma, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    for (Index r = 0, k = 0; r < n; ++r)
      for (Index c = 0; c <= r; ++c, ++k) {
        if (values) {
          values[k] = sigma * p_.H(r, c);
        } else {
          iRow[k] = r, jCol[k] = c;
        }
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.solved = status == Ipopt::SUCCESS;
    out_.infeasible = status == Ipopt::LOCAL_INFEASIBILITY;
    out_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_.objective = obj;
  }

 private:
  const math::QpProblem& p_;
  IpoptQpResult& out_;
};

}  // namespace

IpoptQpResult solveWithIpopt(const math::QpProblem& p, double tol) {
  IpoptQpResult res;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tol);
  app->Options()->SetStringValue("mehrotra_algorithm", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return res;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new QpNlp(p, res);
  app->OptimizeTNLP(nlp);
  return res;
}

}  // namespace stylewalk::test
