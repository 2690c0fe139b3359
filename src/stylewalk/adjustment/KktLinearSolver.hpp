#pragma once
// Our sparse LDL^T (math::SparseLdlt) as Ipopt's linear solver, in place of MUMPS.
// Debian's Ipopt 3.11 ships MUMPS only and installs no header to plug in another solver, but it loads the HSL
// routine MA27 from a shared library at run time (its linear solver loader, `LSL_loadHSL`). This shared library
// (libstylewalk_kkt.so) provides MA27's documented Fortran entry points (MA27ID defaults, MA27AD analyse, MA27BD
// factorise, MA27CD solve), so Ipopt's `linear_solver ma27` runs a SparseLdlt. Those entry points carry no handle:
// they use the KktLinearSolver that a Scope makes current on the calling thread (CentroidalMpc, around each
// Ipopt call), so every NMPC has its own factorisation and threads do not share one.
#include <span>
#include <vector>

#include "stylewalk/math/SparseLdlt.hpp"

namespace stylewalk::adjustment {

class KktLinearSolver {
 public:
  // Points Ipopt's HSL loader at this library (once per process). Throws, naming the reason, if it cannot.
  static void install();

  class Scope {
   public:
    explicit Scope(KktLinearSolver& s);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    KktLinearSolver* previous_;
  };

  // MA27's three phases (the entry points forward to them); 1-based triplets as Ipopt passes them
  void setPattern(int n, const int* rows, const int* cols, int nonzeros);
  math::SparseLdlt::Factorization factorize(const double* values);
  void solve(double* rhs) const;

 private:
  int n_ = 0;
  std::vector<int> rows_, cols_;
  struct Ordering {
    math::SparseLdlt ldlt;
    std::vector<char> zeros;  // the analysed matrix's exact zero diagonals
    bool singular = false;    // that matrix was singular
  };
  std::vector<char> zeroDiagonals(std::span<const double> values) const;
  std::vector<Ordering> orderings_;  // the last few computed, least fill first
  int active_ = 0;                   // the one that factorised last
};

}  // namespace stylewalk::adjustment
