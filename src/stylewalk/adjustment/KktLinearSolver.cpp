#include "stylewalk/adjustment/KktLinearSolver.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>

// Ipopt's HSL loader (exported by libipopt; ThirdParty/HSL's HSLLoader.h): 0 on success
extern "C" int LSL_loadHSL(const char* libname, char* msgbuf, int msglen);

namespace stylewalk::adjustment {

namespace {
thread_local KktLinearSolver* current = nullptr;
}

void KktLinearSolver::install() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&KktLinearSolver::install), &info) || !info.dli_fname) {
      error = "cannot find the path of libstylewalk_kkt.so";
      return;
    }
    char message[512] = {0};
    if (LSL_loadHSL(info.dli_fname, message, sizeof message) != 0)
      error = std::string("Ipopt could not load ") + info.dli_fname + ": " + message;
  });
  if (!error.empty()) throw std::runtime_error("KktLinearSolver: " + error);
}

KktLinearSolver::Scope::Scope(KktLinearSolver& s) : previous_(current) { current = &s; }
KktLinearSolver::Scope::~Scope() { current = previous_; }

// Ipopt calls it at every solve (ReOptimizeTNLP); the pattern is the same each time, and its orderings are kept.
void KktLinearSolver::setPattern(int n, const int* rows, const int* cols, int nonzeros) {
  const auto same = [&] {
    if (n != n_ || static_cast<size_t>(nonzeros) != rows_.size()) return false;
    for (int k = 0; k < nonzeros; ++k)
      if (rows[k] - 1 != rows_[k] || cols[k] - 1 != cols_[k]) return false;
    return true;
  };
  if (same()) return;
  n_ = n;
  rows_.resize(nonzeros), cols_.resize(nonzeros);
  for (int k = 0; k < nonzeros; ++k) rows_[k] = rows[k] - 1, cols_[k] = cols[k] - 1;
  orderings_.clear();
}

// An ordering is chosen for the values it was analysed with (SparseLdlt.hpp). A later matrix of the same pattern
// can need another one (variables reaching their bounds, Ipopt's multiplier estimate: identity in place of the
// Hessian). So a few orderings are kept, tried from the least fill up, and when all meet a zero pivot one is
// computed for these values. An ordering analysed on a singular matrix (the multiplier estimate of every cold
// start: the Jacobian is rank deficient) serves only matrices with the same exact zeros on their diagonal, which
// it reports singular without an analysis each time.
math::SparseLdlt::Factorization KktLinearSolver::factorize(const double* values) {
  const std::span<const double> v(values, rows_.size());
  for (size_t i = 0; i < orderings_.size(); ++i) {
    if (orderings_[i].singular) continue;
    const auto f = orderings_[i].ldlt.factorize(v);
    if (!f.singular) return active_ = static_cast<int>(i), f;
  }
  std::vector<char> zeros = zeroDiagonals(v);
  for (size_t i = 0; i < orderings_.size(); ++i)
    if (orderings_[i].singular && orderings_[i].zeros == zeros)
      return active_ = static_cast<int>(i), orderings_[i].ldlt.factorize(v);
  constexpr size_t kKept = 3;
  if (orderings_.size() == kKept) orderings_.pop_back();  // the most fill
  Ordering& o = orderings_.emplace_back();
  o.ldlt.analyse(n_, rows_, cols_, v);
  const auto f = o.ldlt.factorize(v);
  o.singular = f.singular, o.zeros = std::move(zeros);
  // into its place by fill (moving an ordering moves its factors with it)
  auto at = orderings_.end() - 1;
  for (; at != orderings_.begin() && (at - 1)->ldlt.factorNonzeros() > at->ldlt.factorNonzeros(); --at)
    std::iter_swap(at - 1, at);
  active_ = static_cast<int>(at - orderings_.begin());
  return f;
}

std::vector<char> KktLinearSolver::zeroDiagonals(std::span<const double> values) const {
  std::vector<double> diagonal(n_, 0.0);
  for (size_t k = 0; k < rows_.size(); ++k)
    if (rows_[k] == cols_[k]) diagonal[rows_[k]] += values[k];
  std::vector<char> zero(n_);
  for (int i = 0; i < n_; ++i) zero[i] = diagonal[i] == 0.0;
  return zero;
}

void KktLinearSolver::solve(double* rhs) const { orderings_[active_].ldlt.solve({rhs, static_cast<size_t>(n_)}); }

}  // namespace stylewalk::adjustment

// ---- MA27's Fortran entry points (the HSL MA27 specification), as Ipopt 3.11 calls them ----------------------
// INFO(1) is the status (0 ok, 3 singular, -1 no solver current), INFO(5)/INFO(6) the real/integer workspace to
// allocate (we keep our own, so: the values only), INFO(15) the number of negative pivots.
using stylewalk::adjustment::KktLinearSolver;
using stylewalk::adjustment::current;

extern "C" {

void ma27id_(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

void ma27ad_(int* n, int* nz, int* irn, int* icn, int*, int*, int*, int*, int* nsteps, int*, int*, double*,
             int* info, double* ops) {
  std::fill(info, info + 20, 0);
  *nsteps = 1, *ops = 0;
  if (!current) { info[0] = -1; return; }
  current->setPattern(*n, irn, icn, *nz);
  info[4] = 1, info[5] = 1;  // Ipopt then allocates the nz values only
}

void ma27bd_(int*, int*, int*, int*, double* a, int*, int*, int*, int*, int*, int* maxfrt, int*, int*, double*,
             int* info) {
  std::fill(info, info + 20, 0);
  *maxfrt = 1;
  if (!current) { info[0] = -1; return; }
  const auto f = current->factorize(a);
  info[0] = f.singular ? 3 : 0;
  info[14] = f.negative_pivots;
}

void ma27cd_(int*, double*, int*, int*, int*, double*, int*, double* rhs, int*, int*, int*, double*) {
  if (current) current->solve(rhs);
}

}  // extern "C"
