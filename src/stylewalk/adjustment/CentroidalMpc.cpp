#include "stylewalk/adjustment/CentroidalMpc.hpp"

#include "stylewalk/adjustment/KktLinearSolver.hpp"
#include "stylewalk/math/Constants.hpp"

#include <chrono>
#include <cmath>
#include <dlfcn.h>
#include <limits>
#include <map>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

namespace stylewalk::adjustment {

namespace {
constexpr double kInf = 2e19;  // Ipopt's infinity
constexpr double kG = math::kGravity;
constexpr double kForceBound = 1e3;  // per unit mass, m/s^2: far above any real corner force
constexpr int kNx = 15, kNu = 38;
constexpr int kNe = 4;  // edges of a corner's friction pyramid
const double kCornerSign[4][2] = {{1, 1}, {1, -1}, {-1, -1}, {-1, 1}};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// MUMPS inside Ipopt must not share threads with OpenBLAS/OpenMP (deadlocks or oversubscription on 2 cores).
void pinBlasThreads() {
  static const bool done = [] {
    for (const char* f : {"openblas_set_num_threads", "goto_set_num_threads", "omp_set_num_threads"}) {
      if (auto fn = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, f))) fn(1);
    }
    return true;
  }();
  (void)done;
}
// The step of `seq` in contact at t, or the one that lands next; for a foot in the air whose landing is not
// planned yet (a long swing, the network has not generated the step), the one it lifted off from: its contact
// position stays where it was (not the sequence's first step, whose box would make the problem infeasible).
int stepAtNextOrLast(const control::ContactSequence& seq, double t) {
  const int a = seq.activeAt(t);
  if (a >= 0) return a;
  const int n = seq.nextAfter(t);
  return n >= 0 ? n : static_cast<int>(seq.steps.size()) - 1;
}
}  // namespace

CentroidalMpcParams CentroidalMpcParams::fromConfig(io::Config& c) {
  CentroidalMpcParams p;
  io::ConfigGroup g = c.group("adjustment");
  p.knots = g.integer("knots", p.knots, 2, 200);
  p.sampling_time = g.number("sampling_time", p.sampling_time, 0.005, 0.5);
  p.adjustment_prevention_time = g.number("adjustment_prevention_time", p.adjustment_prevention_time, 0, 2);
  p.friction = g.number("friction", p.friction, 0.01, 2);
  p.corner_half.x() = g.number("corner_half_length", p.corner_half.x(), 0.001, 0.3);
  p.corner_half.y() = g.number("corner_half_width", p.corner_half.y(), 0.001, 0.2);
  p.box_x.x() = g.number("box_x_min", p.box_x.x(), -0.5, 0);
  p.box_x.y() = g.number("box_x_max", p.box_x.y(), 0, 0.5);
  p.box_y_outward.x() = g.number("box_y_inward", p.box_y_outward.x(), -0.5, 0);
  p.box_y_outward.y() = g.number("box_y_outward", p.box_y_outward.y(), 0, 0.5);
  for (int a = 0; a < 3; ++a) {
    const std::string ax = std::string(1, "xyz"[a]);
    p.com_weight[a] = g.number("com_weight_" + ax, p.com_weight[a], 0, 1e6);
    p.force_rate_weight[a] = g.number("force_rate_weight_" + ax, p.force_rate_weight[a], 0, 1e6);
  }
  p.angular_momentum_weight = g.number("angular_momentum_weight", p.angular_momentum_weight, 0, 1e6);
  p.contact_position_weight = g.number("contact_position_weight", p.contact_position_weight, 0, 1e6);
  p.force_symmetry_weight = g.number("force_symmetry_weight", p.force_symmetry_weight, 0, 1e6);
  p.force_weight = g.number("force_weight", p.force_weight, 0, 1e6);
  p.normal_force_per_foot = g.boolean("normal_force_per_foot", p.normal_force_per_foot);
  p.cbf = g.boolean("cbf", p.cbf);
  p.com_z_min = g.number("com_z_min", p.com_z_min, 0.2, 1.5);
  p.com_z_max = g.number("com_z_max", p.com_z_max, 0.2, 1.5);
  p.cbf_horizon = g.integer("cbf_horizon", p.cbf_horizon, 1, 200);
  p.cbf_gamma = g.number("cbf_gamma", p.cbf_gamma, 1e-6, 1);
  p.terminal_capture = g.boolean("terminal_capture", p.terminal_capture);
  p.terminal_capture_margin = g.number("terminal_capture_margin", p.terminal_capture_margin, 0.05, 2);
  p.tolerance = g.number("tolerance", p.tolerance, 1e-10, 1);
  p.max_iterations = g.integer("max_iterations", p.max_iterations, 1, 10000);
  p.warm_start_mu = g.number("warm_start_mu", p.warm_start_mu, 1e-12, 1);
  p.acceptable_iterations = g.integer("acceptable_iterations", p.acceptable_iterations, 0, 10000);
  p.acceptable_tolerance = g.number("acceptable_tolerance", p.acceptable_tolerance, 1e-10, 1);
  p.acceptable_constraint_violation =
      g.number("acceptable_constraint_violation", p.acceptable_constraint_violation, 1e-12, 1);
  p.linear_solver = g.string("linear_solver", p.linear_solver);
  p.validate();
  return p;
}

void CentroidalMpcParams::validate() const {
  if (com_z_min >= com_z_max) throw io::InputError("adjustment.com_z_min must be below adjustment.com_z_max");
  if (cbf_horizon > knots - 1) throw io::InputError("adjustment.cbf_horizon must be below adjustment.knots");
  if (linear_solver != "ldlt" && linear_solver != "mumps")
    throw io::InputError("adjustment.linear_solver must be \"ldlt\" or \"mumps\", not \"" + linear_solver + "\"");
}

// ---------------------------------------------------------------------------------------------------------------
// The NLP: variable/constraint layout, per-solve data, evaluation with exact derivatives.
struct CentroidalMpc::Impl : CentroidalMpc::Evaluator {
  static constexpr int kMaxTerms = 16;
  struct Residual {  // w * (sum coef_a x[idx_a] - target)^2
    int n = 0;
    int idx[kMaxTerms] = {};
    double coef[kMaxTerms] = {};
    double target = 0, w = 0;
    int slot[kMaxTerms * (kMaxTerms + 1) / 2];  // Hessian slots of the pairs (a >= b): a = 0..n-1, b = 0..a
  };
  // The cost's terms (eq. 8): each is a block of consecutive residuals of one knot k (and foot i), recorded when
  // the problem is built, so that the targets and weights of each solve are set per term, not by loop order.
  enum class Term { Com, AngularMomentum, ContactPosition, VelocityRegularisation, NormalForce, ForceSymmetry, ForceRate };
  struct CostBlock {
    Term term;
    int k, i;             // knot, foot (-1: none)
    size_t first, count;  // residuals[first, first + count)
  };

  CentroidalMpcParams p;
  int N, nx_total, n_vars, m_cons;
  // per solve
  std::vector<std::array<bool, 2>> en;        // N + 1 knots: foot i in contact
  std::vector<std::array<bool, 2>> frozen;    // N transitions
  std::vector<std::array<Eigen::Vector3d, 2>> pnom;   // N + 1
  std::vector<std::array<double, 2>> yaw;     // N + 1 (nominal contact frame)
  std::vector<std::array<double, 2>> share;   // N
  std::vector<Eigen::Vector3d> cref;          // N + 1
  Eigen::Matrix<double, kNx, 1> x0;
  Eigen::Vector3d fext = Eigen::Vector3d::Zero(), text = Eigen::Vector3d::Zero();
  std::vector<Residual> residuals;
  std::vector<CostBlock> blocks;
  // derivative structure
  std::vector<int> jac_rows, jac_cols, hess_rows, hess_cols;
  std::vector<std::array<int, 24>> hess_dyn_slots;  // per (k, i, j): 12 (beta, p) + 12 (beta, c) slots
  std::vector<int> hess_cbf_slots;                  // per knot 0..H: z-z slot
  // solution and warm start
  Eigen::VectorXd x, zl, zu, lambda;
  bool have_solution = false;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  KktLinearSolver kkt;  // used when p.linear_solver is "ldlt"
  Ipopt::SmartPtr<Ipopt::TNLP> nlp;
  bool first_solve = true;

  explicit Impl(const CentroidalMpcParams& params);

  // indices
  int sx(int k) const { return kNx * k; }
  int su(int k) const { return nx_total + kNu * k; }
  int bi(int k, int i, int j) const { return su(k) + 4 * kNe * i + kNe * j; }  // the corner's kNe edge weights
  int vi(int k, int i) const { return su(k) + 8 * kNe + 3 * i; }
  int pi(int k, int i) const { return sx(k) + 9 + 3 * i; }
  int rowDyn(int k) const { return kNx + kNx * k; }
  int rowBox(int k, int i) const { return kNx * (N + 1) + (k * 2 + i) * 3; }
  int rowCbf(int k) const { return kNx * (N + 1) + 6 * (N + 1) + k; }
  int cbfRows() const { return p.cbf ? p.cbf_horizon : 0; }
  int rowCapture(int i) const { return rowCbf(cbfRows()) + 2 * i; }  // 2 rows per foot: x, y in its frame
  int captureRows() const { return p.terminal_capture ? 4 : 0; }
  double omega() const { return std::sqrt(kG / std::max(cref[N].z(), 0.1)); }  // of the linear inverted pendulum

  Eigen::Matrix2d toFoot(int k, int i) const {  // R_i' in the plane: world xy into the nominal foot frame
    return Eigen::Rotation2Dd(yaw[k][i]).toRotationMatrix().transpose();
  }
  // The box rows of contact i at knot k for its position c: R_i' (c - c_nom) in the plane, c_z - c_nom,z.
  Eigen::Vector3d boxRows(int k, int i, const Eigen::Vector3d& c) const {
    const Eigen::Vector3d d = c - pnom[k][i];
    Eigen::Vector3d r;
    r << toFoot(k, i) * d.head<2>(), d.z();
    return r;
  }
  Eigen::Vector3d corner(int k, int i, int j) const {  // R_i v_j in world (nominal yaw)
    const Eigen::Vector2d v(kCornerSign[j][0] * p.corner_half.x(), kCornerSign[j][1] * p.corner_half.y());
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    r.head<2>() = toFoot(k, i).transpose() * v;
    return r;
  }
  // The friction pyramid |f_x|, |f_y| <= mu f_z (foot frame) is the cone of its 4 edges: a corner force is
  // f = E beta with beta >= 0, so friction is a bound on the variables, not 16 inequality rows per foot.
  Eigen::Matrix<double, 3, kNe> localEdges() const {
    Eigen::Matrix<double, 3, kNe> L;
    for (int l = 0; l < kNe; ++l) L.col(l) << kCornerSign[l][0] * p.friction, kCornerSign[l][1] * p.friction, 1.0;
    return L;
  }
  Eigen::Matrix<double, 3, kNe> edges(int k, int i) const {  // in world (nominal yaw)
    Eigen::Matrix<double, 3, kNe> E = localEdges();
    E.topRows<2>() = toFoot(k, i).transpose() * E.topRows<2>();
    return E;
  }
  Eigen::Vector3d localForce(const double* X, int k, int i, int j) const {
    return localEdges() * Eigen::Map<const Eigen::Matrix<double, kNe, 1>>(X + bi(k, i, j));
  }
  Eigen::Vector3d force(const double* X, int k, int i, int j) const {
    return edges(k, i) * Eigen::Map<const Eigen::Matrix<double, kNe, 1>>(X + bi(k, i, j));
  }
  // Integrates the dynamics from x0 with the inputs in X (the warm start becomes dynamically consistent).
  void rollout(double* X) const {
    const double T = p.sampling_time;
    Eigen::Map<Eigen::VectorXd> xv(X, n_vars);
    xv.segment<kNx>(0) = x0;
    for (int k = 0; k < N; ++k) {
      const int a = sx(k), b = sx(k + 1);
      const Eigen::Vector3d c = xv.segment<3>(a);
      Eigen::Vector3d acc(0, 0, -kG), torque = Eigen::Vector3d::Zero();
      if (k == 0) acc += fext, torque += text;
      for (int i = 0; i < 2; ++i) {
        if (!en[k][i]) continue;
        for (int j = 0; j < 4; ++j) {
          const Eigen::Vector3d f = force(X, k, i, j);
          acc += f;
          torque += (corner(k, i, j) + xv.segment<3>(pi(k, i)) - c).cross(f);
        }
      }
      xv.segment<3>(b) = c + T * xv.segment<3>(a + 3);
      xv.segment<3>(b + 3) = xv.segment<3>(a + 3) + T * acc;
      xv.segment<3>(b + 6) = xv.segment<3>(a + 6) + T * torque;
      for (int i = 0; i < 2; ++i)
        xv.segment<3>(pi(k + 1, i)) = xv.segment<3>(pi(k, i)) + (frozen[k][i] ? 0.0 : T) * xv.segment<3>(vi(k, i));
    }
  }
  double cbfG(double z) const { return -(z - p.com_z_min) * (z - p.com_z_max); }
  double cbfDg(double z) const { return -(2 * z - p.com_z_min - p.com_z_max); }

  template <typename Emit>
  void emitJacobian(const double* X, Emit&& emit) const;
  void evalConstraints(const double* X, double* g) const;
  void buildResidualSkeleton();
  void buildHessianPattern();
  // the stages of a solve: the horizon's contacts and references, the initial state, the cost's targets and
  // weights, the warm start
  void setHorizon(double t, const control::Plan& nominal, const control::ContactSequence adjusted[2]);
  void setInitialState(double t, const MpcState& s, const control::ContactSequence adjusted[2]);
  void setCost();
  void setBlock(const CostBlock& b);
  void warmStart();
  void hessianValues(const double* X, double sigma, const double* lam, double* values) const;

  // Evaluator
  int n() const override { return n_vars; }
  int m() const override { return m_cons; }
  double objective(const Eigen::VectorXd& X) const override;
  Eigen::VectorXd gradient(const Eigen::VectorXd& X) const override;
  Eigen::VectorXd constraints(const Eigen::VectorXd& X) const override {
    Eigen::VectorXd g(m_cons);
    evalConstraints(X.data(), g.data());
    return g;
  }
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& X) const override {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m_cons, n_vars);
    emitJacobian(X.data(), [&](int r, int c, double v) { J(r, c) += v; });
    return J;
  }
  Eigen::MatrixXd hessian(const Eigen::VectorXd& X, double sigma, const Eigen::VectorXd& lam) const override {
    std::vector<double> v(hess_rows.size());
    hessianValues(X.data(), sigma, lam.data(), v.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_vars, n_vars);
    for (size_t s = 0; s < v.size(); ++s) {
      H(hess_rows[s], hess_cols[s]) += v[s];
      if (hess_rows[s] != hess_cols[s]) H(hess_cols[s], hess_rows[s]) += v[s];
    }
    return H;
  }
  Eigen::VectorXd solution() const override { return x; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override;
};

CentroidalMpc::Impl::Impl(const CentroidalMpcParams& params) : p(params), N(params.knots) {
  nx_total = kNx * (N + 1);
  n_vars = nx_total + kNu * N;
  m_cons = kNx * (N + 1) + 6 * (N + 1) + cbfRows() + captureRows();
  en.assign(N + 1, {false, false});
  frozen.assign(N, {true, true});
  pnom.assign(N + 1, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  yaw.assign(N + 1, {0.0, 0.0});
  share.assign(N, {0.5, 0.5});
  cref.assign(N + 1, Eigen::Vector3d::Zero());
  x = Eigen::VectorXd::Zero(n_vars);
  zl = zu = Eigen::VectorXd::Zero(n_vars);
  lambda = Eigen::VectorXd::Zero(m_cons);
  emitJacobian(x.data(), [&](int r, int c, double) {
    jac_rows.push_back(r);
    jac_cols.push_back(c);
  });
  buildResidualSkeleton();
  buildHessianPattern();
}

template <typename Emit>
void CentroidalMpc::Impl::emitJacobian(const double* X, Emit&& emit) const {
  const double T = p.sampling_time;
  for (int r = 0; r < kNx; ++r) emit(r, r, 1.0);  // initial state
  for (int k = 0; k < N; ++k) {
    const int row = rowDyn(k), a = sx(k), b = sx(k + 1);
    for (int r = 0; r < kNx; ++r) {  // x_{k+1} - x_k - ...
      emit(row + r, b + r, 1.0);
      emit(row + r, a + r, -1.0);
    }
    for (int r = 0; r < 3; ++r) emit(row + r, a + 3 + r, -T);  // c: -T cdot
    const Eigen::Map<const Eigen::Vector3d> c(X + a);
    for (int i = 0; i < 2; ++i) {
      const double e = en[k][i] ? 1.0 : 0.0;
      const Eigen::Map<const Eigen::Vector3d> pc(X + pi(k, i));
      const Eigen::Matrix<double, 3, kNe> E = edges(k, i);
      Eigen::Vector3d fsum = Eigen::Vector3d::Zero();
      for (int j = 0; j < 4; ++j) {
        const int b = bi(k, i, j);
        fsum += E * Eigen::Map<const Eigen::Matrix<double, kNe, 1>>(X + b);
        // cdot: -T f = -T E beta; h: -T (arm x f): d/dbeta = -T [arm]x E, d/dp = +T [f]x, d/dc = -T [f]x
        const Eigen::Matrix<double, 3, kNe> SaE = skew(corner(k, i, j) + pc - c) * E;
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < kNe; ++q) emit(row + 3 + r, b + q, -T * e * E(r, q));
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < kNe; ++q) emit(row + 6 + r, b + q, -T * e * SaE(r, q));
      }
      const Eigen::Matrix3d Sf = skew(fsum);
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) {
          emit(row + 6 + r, pi(k, i) + q, T * e * Sf(r, q));
          emit(row + 6 + r, a + q, -T * e * Sf(r, q));
        }
      const double mv = frozen[k][i] ? 0.0 : 1.0;
      for (int r = 0; r < 3; ++r) emit(row + 9 + 3 * i + r, vi(k, i) + r, -T * mv);
    }
  }
  for (int k = 0; k <= N; ++k)  // box: R_nom' (p - p_nom)
    for (int i = 0; i < 2; ++i) {
      const Eigen::Matrix2d Rt = toFoot(k, i);
      const int row = rowBox(k, i), col = pi(k, i);
      for (int a = 0; a < 2; ++a)
        for (int q = 0; q < 2; ++q) emit(row + a, col + q, Rt(a, q));
      emit(row + 2, col + 2, 1.0);
    }
  for (int k = 0; k < cbfRows(); ++k) {  // g(z_{k+2}) + (gamma - 1) g(z_{k+1})
    emit(rowCbf(k), sx(k + 2) + 2, cbfDg(X[sx(k + 2) + 2]));
    emit(rowCbf(k), sx(k + 1) + 2, (p.cbf_gamma - 1) * cbfDg(X[sx(k + 1) + 2]));
  }
  for (int i = 0; i < captureRows() / 2; ++i) {  // R_i' (c_N + cdot_N / omega - p_iN), xy
    const Eigen::Matrix2d Rt = toFoot(N, i);
    const double w = omega();
    for (int a = 0; a < 2; ++a)
      for (int q = 0; q < 2; ++q) {
        emit(rowCapture(i) + a, sx(N) + q, Rt(a, q));
        emit(rowCapture(i) + a, sx(N) + 3 + q, Rt(a, q) / w);
        emit(rowCapture(i) + a, pi(N, i) + q, -Rt(a, q));
      }
  }
}

void CentroidalMpc::Impl::evalConstraints(const double* X, double* g) const {
  const double T = p.sampling_time;
  const Eigen::Map<const Eigen::VectorXd> xv(X, n_vars);
  for (int r = 0; r < kNx; ++r) g[r] = X[r] - x0[r];
  for (int k = 0; k < N; ++k) {
    const int row = rowDyn(k), a = sx(k), b = sx(k + 1);
    Eigen::Map<Eigen::Matrix<double, kNx, 1>> gk(g + row);
    gk = xv.segment<kNx>(b) - xv.segment<kNx>(a);
    const Eigen::Vector3d c = xv.segment<3>(a);
    Eigen::Vector3d acc(0, 0, -kG), torque = Eigen::Vector3d::Zero();
    if (k == 0) acc += fext, torque += text;
    for (int i = 0; i < 2; ++i) {
      if (!en[k][i]) continue;
      const Eigen::Vector3d pc = xv.segment<3>(pi(k, i));
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector3d f = force(X, k, i, j);
        acc += f;
        torque += (corner(k, i, j) + pc - c).cross(f);
      }
    }
    gk.segment<3>(0) -= T * xv.segment<3>(a + 3);
    gk.segment<3>(3) -= T * acc;
    gk.segment<3>(6) -= T * torque;
    for (int i = 0; i < 2; ++i)
      if (!frozen[k][i]) gk.segment<3>(9 + 3 * i) -= T * xv.segment<3>(vi(k, i));
  }
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < 2; ++i) {
      Eigen::Map<Eigen::Vector3d>(g + rowBox(k, i)) = boxRows(k, i, xv.segment<3>(pi(k, i)));
    }
  for (int k = 0; k < cbfRows(); ++k)
    g[rowCbf(k)] = cbfG(X[sx(k + 2) + 2]) + (p.cbf_gamma - 1) * cbfG(X[sx(k + 1) + 2]);
  for (int i = 0; i < captureRows() / 2; ++i) {
    const Eigen::Vector2d d = xv.segment<2>(sx(N)) + xv.segment<2>(sx(N) + 3) / omega() - xv.segment<2>(pi(N, i));
    Eigen::Map<Eigen::Vector2d>(g + rowCapture(i)) = toFoot(N, i) * d;
  }
}

void CentroidalMpc::Impl::buildResidualSkeleton() {
  auto one = [&](int idx) {
    Residual r;
    r.n = 1, r.idx[0] = idx, r.coef[0] = 1;
    residuals.push_back(r);
  };
  auto block = [&](Term term, int k, int i, auto&& add) {  // the residuals `add` appends, as one named block
    const size_t first = residuals.size();
    add();
    blocks.push_back({term, k, i, first, residuals.size() - first});
  };
  for (int k = 0; k <= N; ++k) {
    block(Term::Com, k, -1, [&] { for (int a = 0; a < 3; ++a) one(sx(k) + a); });
    block(Term::AngularMomentum, k, -1, [&] { for (int a = 0; a < 3; ++a) one(sx(k) + 6 + a); });
    for (int i = 0; i < 2; ++i) block(Term::ContactPosition, k, i, [&] { for (int a = 0; a < 3; ++a) one(pi(k, i) + a); });
  }
  // The force terms are written in the foot frame, where a corner force is L beta with constant L (the
  // symmetry term equals the world one; the rate term does too while the x and y weights are equal).
  const Eigen::Matrix<double, 3, kNe> L = localEdges();
  auto addForce = [&](Residual& r, int b, int a, double scale) {  // + scale * (L beta)_a of the corner at b
    for (int l = 0; l < kNe; ++l) r.idx[r.n] = b + l, r.coef[r.n++] = scale * L(a, l);
  };
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < 2; ++i) {
      block(Term::VelocityRegularisation, k, i, [&] { for (int a = 0; a < 3; ++a) one(vi(k, i) + a); });
      block(Term::NormalForce, k, i, [&] {
        for (int j = 0; j < (p.normal_force_per_foot ? 1 : 4); ++j) {
          Residual r;  // nominal normal force: on the mean of the foot's corners, or per corner
          if (p.normal_force_per_foot) {
            for (int q = 0; q < 4; ++q) addForce(r, bi(k, i, q), 2, 0.25);
          } else {
            addForce(r, bi(k, i, j), 2, 1.0);
          }
          residuals.push_back(r);
        }
      });
      block(Term::ForceSymmetry, k, i, [&] {
        for (int j = 0; j < 4; ++j)
          for (int a = 0; a < 3; ++a) {  // f_j - mean_j f; residual 3 j + a
            Residual r;
            for (int q = 0; q < 4; ++q) addForce(r, bi(k, i, q), a, (q == j ? 1.0 : 0.0) - 0.25);
            residuals.push_back(r);
          }
      });
      block(Term::ForceRate, k, i, [&] {
        for (int j = 0; j < 4; ++j)
          for (int a = 0; a < 3; ++a) {  // k = 0 against the previous solution's first force; residual 3 j + a
            Residual r;
            addForce(r, bi(k, i, j), a, 1.0);
            if (k > 0) addForce(r, bi(k - 1, i, j), a, -1.0);
            residuals.push_back(r);
          }
      });
    }
}

void CentroidalMpc::Impl::setBlock(const CostBlock& b) {
  Residual* r = &residuals[b.first];
  const int k = b.k, i = b.i;
  const double e = i >= 0 && k < N && en[k][i] ? 1.0 : 0.0;  // the force terms count only for a foot in contact
  switch (b.term) {
    case Term::Com: {
      const double wz = 0.5 * p.com_weight.z() * std::exp(-k) + 0.5 * p.com_weight.z();
      const double wc[3] = {p.com_weight.x(), p.com_weight.y(), wz};
      for (int a = 0; a < 3; ++a) r[a].target = cref[k][a], r[a].w = wc[a];
      break;
    }
    case Term::AngularMomentum:
      for (int a = 0; a < 3; ++a) r[a].target = 0, r[a].w = p.angular_momentum_weight;
      break;
    case Term::ContactPosition:
      for (int a = 0; a < 3; ++a) r[a].target = pnom[k][i][a], r[a].w = p.contact_position_weight;
      break;
    case Term::VelocityRegularisation:
      for (int a = 0; a < 3; ++a) r[a].target = 0, r[a].w = p.velocity_regularisation;
      break;
    case Term::NormalForce:
      for (size_t j = 0; j < b.count; ++j) r[j].target = kG * share[k][i] / 4.0, r[j].w = e * p.force_weight;
      break;
    case Term::ForceSymmetry:
      for (size_t q = 0; q < b.count; ++q) r[q].target = 0, r[q].w = e * p.force_symmetry_weight;
      break;
    case Term::ForceRate:
      for (size_t q = 0; q < b.count; ++q) {
        const int j = static_cast<int>(q) / 3, a = static_cast<int>(q) % 3;
        // k = 0: against the first force of the previous solution (shifted), if any
        r[q].target = k == 0 && have_solution ? localForce(x.data(), 1, i, j)[a] : 0.0;
        r[q].w = (k == 0 && !have_solution) ? 0.0 : e * p.force_rate_weight[a];
      }
      break;
  }
}

void CentroidalMpc::Impl::setCost() {
  for (const CostBlock& b : blocks) setBlock(b);
}

void CentroidalMpc::Impl::buildHessianPattern() {
  std::map<std::pair<int, int>, int> slots;
  auto slot = [&](int r, int c) {
    if (r < c) std::swap(r, c);
    auto [it, fresh] = slots.emplace(std::make_pair(r, c), static_cast<int>(hess_rows.size()));
    if (fresh) hess_rows.push_back(r), hess_cols.push_back(c);
    return it->second;
  };
  for (auto& r : residuals) {
    int s = 0;
    for (int a = 0; a < r.n; ++a)
      for (int b = 0; b <= a; ++b) r.slot[s++] = slot(r.idx[a], r.idx[b]);
  }
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) {
        std::array<int, 24> s;
        for (int l = 0; l < kNe; ++l)
          for (int q = 0; q < 3; ++q) {
            s[3 * l + q] = slot(bi(k, i, j) + l, pi(k, i) + q);
            s[12 + 3 * l + q] = slot(bi(k, i, j) + l, sx(k) + q);
          }
        hess_dyn_slots.push_back(s);
      }
  for (int k = 0; k <= cbfRows() + 1; ++k) hess_cbf_slots.push_back(slot(sx(k) + 2, sx(k) + 2));
}

// The Lagrangian Hessian does not depend on x: the costs are quadratic and the constraints at most bilinear
// (dynamics) or quadratic (CBF) in the variables.
void CentroidalMpc::Impl::hessianValues(const double*, double sigma, const double* lam, double* values) const {
  std::fill(values, values + hess_rows.size(), 0.0);
  for (const auto& r : residuals) {
    int s = 0;
    for (int a = 0; a < r.n; ++a)
      for (int b = 0; b <= a; ++b) {
        // d2/dx_a dx_b of w (..)^2 = 2 w c_a c_b; off-diagonal pairs of the same variable count twice
        const double v = 2 * r.w * r.coef[a] * r.coef[b] * sigma;
        values[r.slot[s++]] += (a != b && r.idx[a] == r.idx[b]) ? 2 * v : v;
      }
  }
  // h-dynamics: -T en lambda_h . (arm x E beta), arm = R v + p - c:
  // d2/dbeta dp = -T en E' [lambda]x, d2/dbeta dc = +T en E' [lambda]x
  const double T = p.sampling_time;
  for (int k = 0, n = 0; k < N; ++k) {
    const Eigen::Map<const Eigen::Vector3d> lh(lam + rowDyn(k) + 6);
    const Eigen::Matrix3d S = skew(lh);
    for (int i = 0; i < 2; ++i) {
      const Eigen::Matrix<double, kNe, 3> ES = edges(k, i).transpose() * S;
      for (int j = 0; j < 4; ++j, ++n) {
        if (!en[k][i]) continue;
        for (int l = 0; l < kNe; ++l)
          for (int q = 0; q < 3; ++q) {
            values[hess_dyn_slots[n][3 * l + q]] += -T * ES(l, q);
            values[hess_dyn_slots[n][12 + 3 * l + q]] += T * ES(l, q);
          }
      }
    }
  }
  // CBF: g'' = -2
  for (int k = 0; k < cbfRows(); ++k) {
    values[hess_cbf_slots[k + 2]] += lam[rowCbf(k)] * -2.0;
    values[hess_cbf_slots[k + 1]] += lam[rowCbf(k)] * (p.cbf_gamma - 1) * -2.0;
  }
}

double CentroidalMpc::Impl::objective(const Eigen::VectorXd& X) const {
  double f = 0;
  for (const auto& r : residuals) {
    double e = -r.target;
    for (int a = 0; a < r.n; ++a) e += r.coef[a] * X[r.idx[a]];
    f += r.w * e * e;
  }
  return f;
}

Eigen::VectorXd CentroidalMpc::Impl::gradient(const Eigen::VectorXd& X) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n_vars);
  for (const auto& r : residuals) {
    double e = -r.target;
    for (int a = 0; a < r.n; ++a) e += r.coef[a] * X[r.idx[a]];
    for (int a = 0; a < r.n; ++a) g[r.idx[a]] += 2 * r.w * e * r.coef[a];
  }
  return g;
}

void CentroidalMpc::Impl::bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl,
                                 Eigen::VectorXd& gu) const {
  xl = Eigen::VectorXd::Constant(n_vars, -kInf);
  xu = Eigen::VectorXd::Constant(n_vars, kInf);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) {
        // beta >= 0 is the unilateral contact and the friction pyramid (flat ground). Every edge weight has
        // two finite bounds, so Ipopt's bound structure (and the linear solver's analysis) is the same in every
        // solve; a foot off the ground has its forces fixed at zero.
        xl.segment<kNe>(bi(k, i, j)).setZero();
        xu.segment<kNe>(bi(k, i, j)).setConstant(en[k][i] ? kForceBound : 0.0);
      }
  gl = Eigen::VectorXd::Zero(m_cons);
  gu = Eigen::VectorXd::Zero(m_cons);
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < 2; ++i) {
      // the right box is the mirror of the left one
      const double ylo = i == 0 ? p.box_y_outward.x() : -p.box_y_outward.y();
      const double yhi = i == 0 ? p.box_y_outward.y() : -p.box_y_outward.x();
      gl[rowBox(k, i)] = p.box_x.x(), gu[rowBox(k, i)] = p.box_x.y();
      gl[rowBox(k, i) + 1] = ylo, gu[rowBox(k, i) + 1] = yhi;
    }
  // A contact that cannot move up to knot k (every transition before it frozen) stays where it is: its box holds
  // that place. A frozen landing just outside the box of a regenerated nominal (its yaw turned a little) would
  // otherwise leave the problem infeasible, and Ipopt's restoration fails. Only x and y: the height row stays an
  // equality (a range would change the KKT pattern, and our KKT solver would order it again in every solve).
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k <= N && (k == 0 || frozen[k - 1][i]); ++k) {
      const Eigen::Vector3d v = boxRows(k, i, x0.segment<3>(9 + 3 * i));
      for (int a = 0; a < 2; ++a) {
        gl[rowBox(k, i) + a] = std::min(gl[rowBox(k, i) + a], v[a]);
        gu[rowBox(k, i) + a] = std::max(gu[rowBox(k, i) + a], v[a]);
      }
    }
  for (int k = 0; k < cbfRows(); ++k) gl[rowCbf(k)] = 0, gu[rowCbf(k)] = kInf;
  for (int i = 0; i < captureRows() / 2; ++i) {
    // only in single support at the horizon's end; else relaxed (finite bounds: the structure stays the same)
    const bool single = en[N][i] && !en[N][1 - i];
    const Eigen::Vector2d half = single ? Eigen::Vector2d(p.terminal_capture_margin * p.corner_half)
                                        : Eigen::Vector2d(kForceBound, kForceBound);
    gl.segment<2>(rowCapture(i)) = -half, gu.segment<2>(rowCapture(i)) = half;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Ipopt adapter.
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Adds the time of its scope to `ms` (the solve's profile: our callbacks vs the rest: Ipopt, its linear solver).
struct AccumulatingTimer {
  explicit AccumulatingTimer(double& ms) : ms_(ms), t0_(std::chrono::steady_clock::now()) {}
  ~AccumulatingTimer() { ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_).count(); }
  double& ms_;
  std::chrono::steady_clock::time_point t0_;
};

class MpcNlp : public Ipopt::TNLP {
 public:
  explicit MpcNlp(CentroidalMpc::Impl& p) : p_(p) {}
  bool warm = false;
  bool converged = false;
  double functions_ms = 0, jacobian_ms = 0, hessian_ms = 0;  // this solve's callbacks

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.n_vars, m = p_.m_cons;
    nnz_jac = static_cast<Index>(p_.jac_rows.size());
    nnz_h = static_cast<Index>(p_.hess_rows.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    Eigen::VectorXd a, b, c, d;
    p_.bounds(a, b, c, d);
    std::copy_n(a.data(), n, xl), std::copy_n(b.data(), n, xu), std::copy_n(c.data(), m, gl), std::copy_n(d.data(), m, gu);
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool init_z, Number* zl, Number* zu, Index m, bool init_l,
                          Number* l) override {
    std::copy_n(p_.x.data(), n, x);
    if (init_z) std::copy_n(p_.zl.data(), n, zl), std::copy_n(p_.zu.data(), n, zu);
    if (init_l) std::copy_n(p_.lambda.data(), m, l);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    AccumulatingTimer timer(functions_ms);
    f = p_.objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    AccumulatingTimer timer(functions_ms);
    Eigen::Map<Eigen::VectorXd>(g, n) = p_.gradient(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    AccumulatingTimer timer(functions_ms);
    p_.evalConstraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      std::copy(p_.jac_rows.begin(), p_.jac_rows.end(), iRow);
      std::copy(p_.jac_cols.begin(), p_.jac_cols.end(), jCol);
      return true;
    }
    AccumulatingTimer timer(jacobian_ms);
    size_t s = 0;
    p_.emitJacobian(x, [&](int, int, double v) { values[s++] = v; });
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (!values) {
      std::copy(p_.hess_rows.begin(), p_.hess_rows.end(), iRow);
      std::copy(p_.hess_cols.begin(), p_.hess_cols.end(), jCol);
      return true;
    }
    AccumulatingTimer timer(hessian_ms);
    p_.hessianValues(x, sigma, lambda, values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* zl, const Number* zu,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    if (!converged) return;
    p_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    p_.zl = Eigen::Map<const Eigen::VectorXd>(zl, n);
    p_.zu = Eigen::Map<const Eigen::VectorXd>(zu, n);
    p_.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

 private:
  CentroidalMpc::Impl& p_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------------------------

CentroidalMpc::CentroidalMpc(CentroidalMpcParams p) : p_(p), impl_(std::make_unique<Impl>(p)) {
  p_.validate();
  pinBlasThreads();
  impl_->app = IpoptApplicationFactory();
  auto opt = impl_->app->Options();
  opt->SetIntegerValue("print_level", 0);
  opt->SetStringValue("sb", "yes");
  // The constraint Jacobian is rank deficient (with delta_c = 0 every iteration's first factorisation was
  // singular and Ipopt factorised again with delta_c > 0): regularising from the start halves the factorisations,
  // with the same iterations (bench_adjustment: 2 median, 6 p99, 8 max either way)
  opt->SetStringValue("perturb_always_cd", "yes");
  // A cold start's least-squares multiplier estimate is singular for the same reason, and cost our KKT solver an
  // ordering of its own: cold starts begin from zero multipliers instead (bench_adjustment: the first solve's
  // 86 ms become 44 ms, cold iterations median 5 instead of 6)
  opt->SetNumericValue("constr_mult_init_max", 0);
  if (p_.linear_solver == "ldlt") {
    KktLinearSolver::install();
    opt->SetStringValue("linear_solver", "ma27");  // i.e. ours, see KktLinearSolver.hpp
    opt->SetStringValue("linear_system_scaling", "none");
  } else {
    opt->SetStringValue("linear_solver", "mumps");
    opt->SetIntegerValue("mumps_pivot_order", 6);
    // no MUMPS scaling (the problem is per unit mass, its entries within a few decades): 10 % less per
    // iteration, p99 30 ms instead of 36 ms (bench_adjustment 6)
    opt->SetIntegerValue("mumps_scaling", 0);
    opt->SetIntegerValue("mumps_permuting_scaling", 0);
  }
  opt->SetNumericValue("tol", p_.tolerance);
  opt->SetNumericValue("acceptable_tol", p_.acceptable_tolerance);
  opt->SetIntegerValue("acceptable_iter", p_.acceptable_iterations);
  opt->SetNumericValue("acceptable_constr_viol_tol", p_.acceptable_constraint_violation);
  opt->SetStringValue("mu_strategy", "monotone");  // with the warm start: 3.6 iterations on average vs 4.8 (adaptive)
  opt->SetStringValue("fixed_variable_treatment", "relax_bounds");
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt initialisation failed");
  impl_->nlp = new MpcNlp(*impl_);
}

CentroidalMpc::~CentroidalMpc() = default;

int CentroidalMpc::variables() const { return impl_->n_vars; }
int CentroidalMpc::constraints() const { return impl_->m_cons; }
int CentroidalMpc::jacobianNonzeros() const { return static_cast<int>(impl_->jac_rows.size()); }
int CentroidalMpc::hessianNonzeros() const { return static_cast<int>(impl_->hess_rows.size()); }
const CentroidalMpc::Evaluator& CentroidalMpc::evaluator() const { return *impl_; }

void CentroidalMpc::Impl::setHorizon(double t, const control::Plan& nominal, const control::ContactSequence adjusted[2]) {
  const double T = p.sampling_time;
  // contact schedule and nominal positions
  for (int k = 0; k <= N; ++k) {
    const double tk = t + k * T;
    for (int i = 0; i < 2; ++i) {
      const auto& seq = nominal.feet[i];
      en[k][i] = seq.activeAt(tk) >= 0;
      const int idx = stepAtNextOrLast(seq, tk);
      // a contact that has landed by now keeps where it really landed; future ones are nominal
      const auto& step = seq.steps[idx].t_on <= t ? adjusted[i].steps[idx] : seq.steps[idx];
      pnom[k][i] = step.position;
      yaw[k][i] = step.yaw;
    }
  }
  // which contacts can move, and the normal-force shares
  for (int k = 0; k < N; ++k) {
    const double t1 = t + (k + 1) * T;
    for (int i = 0; i < 2; ++i) {
      const auto& seq = nominal.feet[i];
      const bool air = seq.activeAt(t1) < 0;
      const int next = seq.nextAfter(t1);
      frozen[k][i] = !(air && next >= 0 && seq.steps[next].t_on - t1 > p.adjustment_prevention_time);
    }
    const double tk = t + k * T;
    const bool l = en[k][0], r = en[k][1];
    if (l && r) {
      // double support: the share of each foot follows the nominal ZMP along the segment between the feet, i.e.
      // the paper's linear interpolation across the transition for a plan whose ZMP moves linearly between them
      const Eigen::Vector2d pl = pnom[k][0].head<2>(), pr = pnom[k][1].head<2>(), d = pl - pr;
      const Eigen::Vector2d z = nominal.centroidal.at(tk).zmp;
      const double w = std::clamp((z - pr).dot(d) / std::max(d.squaredNorm(), 1e-9), 0.0, 1.0);
      share[k] = {w, 1 - w};
    } else {
      share[k] = {l ? 1.0 : 0.0, r ? 1.0 : 0.0};
    }
  }
  for (int k = 0; k <= N; ++k) cref[k] = nominal.centroidal.at(t + k * T).com;
}

void CentroidalMpc::Impl::setInitialState(double t, const MpcState& s, const control::ContactSequence adjusted[2]) {
  // measured or integrated centroidal state, current contact positions
  x0.segment<3>(0) = s.com, x0.segment<3>(3) = s.com_vel, x0.segment<3>(6) = s.ang_mom;
  for (int i = 0; i < 2; ++i) x0.segment<3>(9 + 3 * i) = adjusted[i].steps[stepAtNextOrLast(adjusted[i], t)].position;
  fext = s.external_force, text = s.external_torque;
}

void CentroidalMpc::Impl::warmStart() {
  // the previous solution shifted by one knot; else the references
  if (have_solution) {
    // primal and bound multipliers per knot, constraint multipliers per knot block
    for (Eigen::VectorXd* v : {&x, &zl, &zu}) {
      for (int k = 0; k < N; ++k) v->segment<kNx>(sx(k)) = v->segment<kNx>(sx(k + 1));
      for (int k = 0; k + 1 < N; ++k) v->segment<kNu>(su(k)) = v->segment<kNu>(su(k + 1));
    }
    Eigen::VectorXd& l = lambda;
    for (int k = 0; k + 1 < N; ++k) l.segment<kNx>(rowDyn(k)) = l.segment<kNx>(rowDyn(k + 1));
    for (int k = 0; k < N; ++k) l.segment<6>(rowBox(k, 0)) = l.segment<6>(rowBox(k + 1, 0));
    for (int k = 0; k + 1 < cbfRows(); ++k) l[rowCbf(k)] = l[rowCbf(k + 1)];
    x.segment<kNx>(0) = x0;
  } else {
    for (int k = 0; k <= N; ++k) {
      x.segment<3>(sx(k)) = cref[k];
      x.segment<3>(sx(k) + 3).setZero();
      x.segment<3>(sx(k) + 6).setZero();
      for (int i = 0; i < 2; ++i) x.segment<3>(pi(k, i)) = pnom[k][i];
    }
    x.segment<kNx>(0) = x0;
  }
  for (int k = 0; k < N; ++k)  // forces consistent with the contact schedule
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) {
        auto beta = x.segment<kNe>(bi(k, i, j));  // the normal force is the sum of the edge weights
        if (!en[k][i]) {
          beta.setZero();
        } else if (!have_solution || beta.sum() <= 0) {
          beta.setConstant(kG * std::max(share[k][i], 0.1) / (4.0 * kNe));
        }
      }
  if (have_solution) rollout(x.data());
}

const MpcSolution& CentroidalMpc::solve(double t, const MpcState& s, const control::Plan& nominal,
                                        const control::ContactSequence adjusted[2]) {
  Impl& P = *impl_;
  P.setHorizon(t, nominal, adjusted);
  P.setInitialState(t, s, adjusted);
  P.setCost();  // before the warm start: the rate term's k = 0 target is the previous solution's force
  P.warmStart();
  optimize();
  readSolution(t, nominal);
  return sol_;
}

void CentroidalMpc::optimize() {
  Impl& P = *impl_;
  auto opt = P.app->Options();
  opt->SetIntegerValue("max_iter", p_.max_iterations);
  const bool warm = P.have_solution && !cold_;
  opt->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  if (warm) {
    for (const char* o : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                          "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      opt->SetNumericValue(o, 1e-6);
  }
  opt->SetNumericValue("mu_init", warm ? p_.warm_start_mu : 0.1);
  const auto t0 = std::chrono::steady_clock::now();
  auto* nlp = static_cast<MpcNlp*>(Ipopt::GetRawPtr(P.nlp));
  const Eigen::VectorXd x_before = P.x;
  nlp->functions_ms = nlp->jacobian_ms = nlp->hessian_ms = 0;
  // The forces of a foot off the ground are fixed at zero; with relaxed bounds they stay variables, so the
  // KKT pattern never changes and our KKT solver keeps its orderings from solve to solve.
  const KktLinearSolver::Scope kkt(P.kkt);
  const Ipopt::ApplicationReturnStatus st = P.first_solve ? P.app->OptimizeTNLP(P.nlp) : P.app->ReOptimizeTNLP(P.nlp);
  P.first_solve = false;
  sol_.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  sol_.functions_ms = nlp->functions_ms, sol_.jacobian_ms = nlp->jacobian_ms, sol_.hessian_ms = nlp->hessian_ms;
  sol_.iterations = Ipopt::IsValid(P.app->Statistics()) ? P.app->Statistics()->IterationCount() : 0;
  sol_.ok = nlp->converged && (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level);
  if (!sol_.ok) {
    ++failures_;
    P.x = x_before;  // keep the shifted previous plan (or the reference guess on the first solve)
  }
  P.have_solution = P.have_solution || sol_.ok;
}

void CentroidalMpc::readSolution(double t, const control::Plan& nominal) {
  const Impl& P = *impl_;
  const int N = P.N;
  sol_.com.resize(N + 1), sol_.com_vel.resize(N + 1), sol_.ang_mom.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    sol_.com[k] = P.x.segment<3>(P.sx(k));
    sol_.com_vel[k] = P.x.segment<3>(P.sx(k) + 3);
    sol_.ang_mom[k] = P.x.segment<3>(P.sx(k) + 6);
  }
  for (int i = 0; i < 2; ++i) {
    sol_.landing_step[i] = -1;
    sol_.landing[i] = P.x0.segment<3>(9 + 3 * i);
    for (int k = 1; k <= N; ++k) {
      if (P.en[k][i] && !P.en[k - 1][i]) {
        sol_.landing[i] = P.x.segment<3>(P.pi(k, i));
        sol_.landing_step[i] = nominal.feet[i].activeAt(t + k * p_.sampling_time);
        break;
      }
    }
  }
  sol_.zmps.resize(N);
  for (int k = 0; k < N; ++k) {  // centre of pressure of the corner forces (flat ground)
    double fz = 0;
    Eigen::Vector2d cop = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector3d f = P.force(P.x.data(), k, i, j);
        if (k == 0) sol_.forces0[i][j] = f;
        if (!P.en[k][i]) continue;
        cop += f.z() * (P.corner(k, i, j) + P.x.segment<3>(P.pi(k, i))).head<2>();
        fz += f.z();
      }
    sol_.zmps[k] = fz > 1e-9 ? Eigen::Vector2d(cop / fz) : sol_.com[k].head<2>();
  }
  sol_.zmp = sol_.zmps[0];
}

}  // namespace stylewalk::adjustment
