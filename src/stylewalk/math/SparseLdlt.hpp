#pragma once
// Sparse symmetric LDL^T factorisation for the NMPC's KKT systems (the linear solver under Ipopt, see
// adjustment/KktLinearSolver.cpp): a minimum-degree ordering, supernodes of columns with nested structure, a
// multifrontal numeric factorisation with dense Eigen kernels, and 1x1 pivots in the order of the analysis.
//
// A KKT matrix is indefinite with zero diagonal entries (the constraints' rows, primal variables without
// curvature), so not every order can be eliminated without pivoting. analyse() therefore runs the minimum-degree
// elimination numerically on the values it is given and takes as pivots only nodes whose current diagonal passes
// a threshold test (as MA27 does within its fronts). factorize() then follows that order on new values; a pivot
// below `pivot_floor` times the largest |entry| of its row makes it report the matrix as singular (the caller
// analyses again with these values, or regularises). The NMPC's KKT matrices span 1e-9 to 1e12 (barrier terms
// of variables at their bounds), hence a floor per row. Refining the solution is left to Ipopt.
// The pattern is fixed after analyse(); factorize() and solve() do not allocate.
#include <span>
#include <vector>

namespace stylewalk::math {

class SparseLdlt {
 public:
  struct Factorization {
    bool singular = false;
    int negative_pivots = 0;  // = negative eigenvalues (Sylvester's law of inertia)
  };

  // n x n symmetric matrix given by (row, col, value) triplets, 0-based, of either triangle or both (each
  // off-diagonal pair once); duplicates are summed. The ordering is chosen for `values`.
  void analyse(int n, std::span<const int> rows, std::span<const int> cols, std::span<const double> values);
  // values in the order of analyse()'s triplets
  Factorization factorize(std::span<const double> values);
  // x := A^-1 x, after a factorisation that was not singular
  void solve(std::span<double> x) const;

  bool analysed() const { return n_ > 0; }
  long factorNonzeros() const { return static_cast<long>(panel_.size()); }
  int supernodes() const { return static_cast<int>(snodes_.size()); }
  double pivot_floor = 1e-12;      // relative to the largest |entry| of the pivot's row in the matrix
  double pivot_threshold = 1e-13;  // analysis: |pivot| >= this * the largest remaining entry of its row

 private:
  struct Supernode {
    int first = 0, cols = 0, rows = 0;  // columns [first, first + cols); rows = cols + below
    long panel = 0, update = 0;         // offsets of the (rows x cols) panel and (below x below) update
    int row_index = 0;                  // offset of its rows (global positions) in row_list_
    int child_begin = 0, child_end = 0; // its children in children_
  };
  struct GraphRow {  // a node's row in the elimination graph: remaining neighbours (sorted), current entries
    std::vector<int> idx;
    std::vector<double> val;
    double diagonal = 0;
  };
  static double eliminateInto(const GraphRow& u_row, const GraphRow& v_row, int u, int v, double a_uv, double d,
                              GraphRow& out);
  void order(std::vector<GraphRow>& graph, std::vector<std::vector<int>>& structure);
  void buildSupernodes(const std::vector<std::vector<int>>& structure);
  void factorSupernode(const Supernode& s, Factorization& f);

  int n_ = 0;
  std::vector<int> perm_, position_;  // elimination position -> node, node -> position
  std::vector<Supernode> snodes_;
  std::vector<int> row_list_;          // rows of every supernode, global positions
  std::vector<int> children_;          // child supernodes, grouped by parent
  std::vector<int> relative_;          // per supernode: where its rows below sit in its parent's rows
  std::vector<long> relative_begin_;
  struct Entry {
    long target;   // its place in panel_
    int row, col;  // its row and column, elimination positions
  };
  std::vector<Entry> entries_;         // per triplet
  std::vector<double> panel_, update_, diagonal_;
  std::vector<double> work_;           // the update products' scratch
  mutable std::vector<double> solve_;  // solve()'s vector, in elimination order
  std::vector<double> row_scale_;      // per position: the largest |entry| of its row in the matrix
};

}  // namespace stylewalk::math
