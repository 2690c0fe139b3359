#include "stylewalk/math/SparseLdlt.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace stylewalk::math {

// u's row after eliminating v (pivot d): the union of u's and v's neighbours without u and v, each entry
// a_uw - a_uv a_vw / d. Returns the largest |entry|.
double SparseLdlt::eliminateInto(const GraphRow& u_row, const GraphRow& v_row, int u, int v, double a_uv, double d,
                                 GraphRow& out) {
  out.idx.clear(), out.val.clear();
  const double f = a_uv / d;
  double largest = 0;
  size_t i = 0, j = 0;
  while (i < u_row.idx.size() || j < v_row.idx.size()) {
    int w;
    double a;
    if (j == v_row.idx.size() || (i < u_row.idx.size() && u_row.idx[i] < v_row.idx[j])) {
      w = u_row.idx[i], a = u_row.val[i++];
    } else if (i == u_row.idx.size() || v_row.idx[j] < u_row.idx[i]) {
      w = v_row.idx[j], a = -f * v_row.val[j++];
    } else {
      w = u_row.idx[i], a = u_row.val[i++] - f * v_row.val[j++];
    }
    if (w == u || w == v) continue;
    out.idx.push_back(w), out.val.push_back(a);
    largest = std::max(largest, std::abs(a));
  }
  return largest;
}

void SparseLdlt::analyse(int n, std::span<const int> rows, std::span<const int> cols, std::span<const double> values) {
  if (n <= 0 || rows.size() != cols.size() || values.size() != rows.size())
    throw std::invalid_argument("SparseLdlt::analyse: need n > 0 and as many rows, cols and values");
  std::vector<std::vector<std::pair<int, double>>> entries(n);
  std::vector<double> diagonal(n, 0.0);
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k], c = cols[k];
    if (r < 0 || r >= n || c < 0 || c >= n)
      throw std::invalid_argument("SparseLdlt::analyse: entry " + std::to_string(k) + " out of range");
    if (r == c) diagonal[r] += values[k];
    else entries[r].push_back({c, values[k]}), entries[c].push_back({r, values[k]});
  }
  std::vector<GraphRow> graph(n);
  for (int v = 0; v < n; ++v) {
    auto& e = entries[v];
    std::sort(e.begin(), e.end(), [](auto& x, auto& y) { return x.first < y.first; });
    for (const auto& [w, a] : e) {
      if (!graph[v].idx.empty() && graph[v].idx.back() == w) graph[v].val.back() += a;  // duplicates summed
      else graph[v].idx.push_back(w), graph[v].val.push_back(a);
    }
    graph[v].diagonal = diagonal[v];
  }
  n_ = n;
  std::vector<std::vector<int>> structure;
  order(graph, structure);
  buildSupernodes(structure);

  std::vector<int> snode_of(n);
  for (int s = 0; s < supernodes(); ++s)
    for (int j = 0; j < snodes_[s].cols; ++j) snode_of[snodes_[s].first + j] = s;
  entries_.resize(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const int a = position_[rows[k]], b = position_[cols[k]];
    const int hi = std::max(a, b), lo = std::min(a, b);
    const Supernode& s = snodes_[snode_of[lo]];
    const int* r = &row_list_[s.row_index];
    const int row = static_cast<int>(std::lower_bound(r, r + s.rows, hi) - r);
    entries_[k] = {s.panel + static_cast<long>(lo - s.first) * s.rows + row, a, b};
  }
}

// Minimum degree on the elimination graph, carried out numerically with the analysed values: a node is a
// candidate pivot only while |its current diagonal| >= pivot_threshold * its largest remaining entry. (A fixed
// order chosen from the pattern alone meets exact zeros: two nodes of zero diagonal coupled to one constraint
// row each get a rank-one update from it, and the second one's pivot cancels to 0.) Ties go to a neighbour of
// the node eliminated last, so that nodes of one clique follow each other (one supernode). Records each node's
// neighbours when it is eliminated: the pattern of its column of L.
void SparseLdlt::order(std::vector<GraphRow>& graph, std::vector<std::vector<int>>& structure) {
  const int n = n_;
  std::vector<std::vector<int>> by_node(n);
  std::vector<char> done(n, 0), candidate(n, 0);
  std::vector<double> largest(n, 0.0);
  std::set<std::pair<int, int>> queue;  // (degree, node) of the candidates
  auto classify = [&](int u) {
    candidate[u] = std::abs(graph[u].diagonal) >= pivot_threshold * largest[u] && graph[u].diagonal != 0;
    if (candidate[u]) queue.insert({static_cast<int>(graph[u].idx.size()), u});
  };
  for (int v = 0; v < n; ++v) {
    for (double a : graph[v].val) largest[v] = std::max(largest[v], std::abs(a));
    classify(v);
  }
  perm_.clear();
  std::vector<int> last;
  GraphRow merged;
  while (static_cast<int>(perm_.size()) < n) {
    int v = -1;
    if (!queue.empty()) {
      const int least = queue.begin()->first;
      for (int u : last)
        if (candidate[u] && static_cast<int>(graph[u].idx.size()) == least) { v = u; break; }
      if (v < 0) v = queue.begin()->second;
    } else {  // no acceptable pivot left: the relatively largest diagonal (the matrix is (nearly) singular)
      double best = -1;
      for (int u = 0; u < n; ++u) {
        const double r = std::abs(graph[u].diagonal) / std::max(largest[u], 1e-300);
        if (!done[u] && r > best) best = r, v = u;
      }
    }
    if (candidate[v]) queue.erase({static_cast<int>(graph[v].idx.size()), v});
    done[v] = 1;
    perm_.push_back(v);
    const GraphRow& row = graph[v];
    const double d = row.diagonal != 0 ? row.diagonal : 1.0;
    for (size_t t = 0; t < row.idx.size(); ++t) {
      const int u = row.idx[t];
      const double a_uv = row.val[t];
      if (candidate[u]) queue.erase({static_cast<int>(graph[u].idx.size()), u});
      largest[u] = eliminateInto(graph[u], row, u, v, a_uv, d, merged);
      std::swap(graph[u].idx, merged.idx), std::swap(graph[u].val, merged.val);
      graph[u].diagonal -= a_uv * a_uv / d;
      classify(u);
    }
    last = row.idx;
    by_node[v] = std::move(graph[v].idx);
    graph[v].val.clear();
  }
  position_.assign(n, 0);
  for (int k = 0; k < n; ++k) position_[perm_[k]] = k;
  structure.assign(n, {});
  for (int v = 0; v < n; ++v) {
    auto& s = structure[position_[v]];
    for (int u : by_node[v]) s.push_back(position_[u]);
    std::sort(s.begin(), s.end());
  }
}

// Consecutive columns j-1, j whose patterns nest (pattern(j-1) = {j} + pattern(j)) share one dense panel.
void SparseLdlt::buildSupernodes(const std::vector<std::vector<int>>& structure) {
  snodes_.clear();
  for (int j = 0; j < n_; ++j) {
    const auto& prev = j > 0 ? structure[j - 1] : structure[0];
    if (j > 0 && !prev.empty() && prev[0] == j && prev.size() == structure[j].size() + 1) ++snodes_.back().cols;
    else snodes_.push_back({j, 1});
  }
  std::vector<int> snode_of(n_), parent(snodes_.size(), -1);
  for (int s = 0; s < supernodes(); ++s)
    for (int j = 0; j < snodes_[s].cols; ++j) snode_of[snodes_[s].first + j] = s;
  row_list_.clear();
  long panel = 0, update = 0;
  size_t scratch = 0;
  for (int s = 0; s < supernodes(); ++s) {
    Supernode& sn = snodes_[s];
    const auto& below = structure[sn.first + sn.cols - 1];
    sn.rows = sn.cols + static_cast<int>(below.size());
    sn.row_index = static_cast<int>(row_list_.size());
    for (int j = 0; j < sn.cols; ++j) row_list_.push_back(sn.first + j);
    row_list_.insert(row_list_.end(), below.begin(), below.end());
    sn.panel = panel, sn.update = update;
    panel += static_cast<long>(sn.rows) * sn.cols;
    update += static_cast<long>(below.size()) * static_cast<long>(below.size());
    scratch = std::max(scratch, below.size() * sn.cols);
    if (!below.empty()) parent[s] = snode_of[below[0]];
  }
  // children grouped by parent (counting sort), and where each child's rows below sit in its parent's rows
  std::vector<int> count(snodes_.size() + 1, 0);
  for (int s = 0; s < supernodes(); ++s)
    if (parent[s] >= 0) ++count[parent[s] + 1];
  for (size_t s = 0; s < snodes_.size(); ++s) count[s + 1] += count[s];
  children_.assign(count.back(), 0);
  for (int s = 0; s < supernodes(); ++s) snodes_[s].child_begin = snodes_[s].child_end = count[s];
  for (int s = 0; s < supernodes(); ++s)
    if (parent[s] >= 0) children_[snodes_[parent[s]].child_end++] = s;
  relative_.clear();
  relative_begin_.assign(snodes_.size(), 0);
  for (int s = 0; s < supernodes(); ++s) {
    relative_begin_[s] = static_cast<long>(relative_.size());
    if (parent[s] < 0) continue;
    const Supernode& c = snodes_[s];
    const Supernode& p = snodes_[parent[s]];
    const int* pr = &row_list_[p.row_index];
    for (int i = c.cols; i < c.rows; ++i) {
      const int r = row_list_[c.row_index + i];
      const int at = static_cast<int>(std::lower_bound(pr, pr + p.rows, r) - pr);
      if (at == p.rows || pr[at] != r) throw std::logic_error("SparseLdlt: a child's rows are not in its parent's");
      relative_.push_back(at);
    }
  }
  panel_.assign(panel, 0.0);
  update_.assign(update, 0.0);
  diagonal_.assign(n_, 0.0);
  row_scale_.assign(n_, 0.0);
  work_.assign(std::max<size_t>(scratch, 1), 0.0);
  solve_.assign(n_, 0.0);
}

SparseLdlt::Factorization SparseLdlt::factorize(std::span<const double> values) {
  if (values.size() != entries_.size())
    throw std::invalid_argument("SparseLdlt::factorize: values do not match the analysed pattern");
  std::fill(panel_.begin(), panel_.end(), 0.0);
  std::fill(row_scale_.begin(), row_scale_.end(), 0.0);
  for (size_t k = 0; k < values.size(); ++k) {
    const Entry& e = entries_[k];
    panel_[e.target] += values[k];
    const double a = std::abs(values[k]);
    row_scale_[e.row] = std::max(row_scale_[e.row], a), row_scale_[e.col] = std::max(row_scale_[e.col], a);
  }
  Factorization f;
  for (const Supernode& s : snodes_) factorSupernode(s, f);
  return f;
}

// The front of supernode s: its panel (its columns, original entries already in place) and the update it passes
// to its parent. Children's updates are added first (extend-add), then its columns are eliminated.
void SparseLdlt::factorSupernode(const Supernode& s, Factorization& f) {
  double* P = &panel_[s.panel];
  const int ld = s.rows, nc = s.cols, m = s.rows - s.cols;
  double* U = &update_[s.update];
  std::fill(U, U + static_cast<long>(m) * m, 0.0);
  for (int ci = s.child_begin; ci < s.child_end; ++ci) {
    const Supernode& c = snodes_[children_[ci]];
    const int mc = c.rows - c.cols;
    const double* Uc = &update_[c.update];
    const int* rel = &relative_[relative_begin_[children_[ci]]];
    for (int b = 0; b < mc; ++b) {
      const int rb = rel[b];
      for (int a = b; a < mc; ++a) {
        const double v = Uc[a + static_cast<long>(b) * mc];
        if (rb < nc) P[rel[a] + static_cast<long>(rb) * ld] += v;
        else U[(rel[a] - nc) + static_cast<long>(rb - nc) * m] += v;
      }
    }
  }
  for (int k = 0; k < nc; ++k) {
    double* lk = P + static_cast<long>(k) * ld;
    double d = lk[k];
    const double floor = pivot_floor * row_scale_[s.first + k];
    if (!(std::abs(d) > floor) || floor == 0) f.singular = true, d = floor > 0 ? std::copysign(floor, d) : 1.0;
    if (d < 0) ++f.negative_pivots;
    diagonal_[s.first + k] = d;
    for (int i = k + 1; i < ld; ++i) lk[i] /= d;
    for (int j = k + 1; j < nc; ++j) {
      const double t = d * lk[j];
      double* pj = P + static_cast<long>(j) * ld;
      for (int i = j; i < ld; ++i) pj[i] -= t * lk[i];
    }
  }
  if (m == 0) return;
  using Stride = Eigen::OuterStride<>;
  const Eigen::Map<const Eigen::MatrixXd, 0, Stride> L21(P + nc, m, nc, Stride(ld));
  Eigen::Map<Eigen::MatrixXd> W(work_.data(), m, nc);
  W = L21 * Eigen::Map<const Eigen::VectorXd>(&diagonal_[s.first], nc).asDiagonal();
  Eigen::Map<Eigen::MatrixXd> Um(U, m, m);
  Um.triangularView<Eigen::Lower>() -= W * L21.transpose();
}

void SparseLdlt::solve(std::span<double> x) const {
  if (static_cast<int>(x.size()) != n_) throw std::invalid_argument("SparseLdlt::solve: wrong size");
  double* y = solve_.data();
  for (int i = 0; i < n_; ++i) y[position_[i]] = x[i];
  for (const Supernode& s : snodes_) {  // L y = b
    const double* P = &panel_[s.panel];
    const int* rows = &row_list_[s.row_index];
    for (int k = 0; k < s.cols; ++k) {
      const double yk = y[s.first + k];
      const double* lk = P + static_cast<long>(k) * s.rows;
      for (int i = k + 1; i < s.rows; ++i) y[rows[i]] -= lk[i] * yk;
    }
  }
  for (int j = 0; j < n_; ++j) y[j] /= diagonal_[j];
  for (auto s = snodes_.rbegin(); s != snodes_.rend(); ++s) {  // L' x = y
    const double* P = &panel_[s->panel];
    const int* rows = &row_list_[s->row_index];
    for (int k = s->cols - 1; k >= 0; --k) {
      const double* lk = P + static_cast<long>(k) * s->rows;
      double t = y[s->first + k];
      for (int i = k + 1; i < s->rows; ++i) t -= lk[i] * y[rows[i]];
      y[s->first + k] = t;
    }
  }
  for (int i = 0; i < n_; ++i) x[i] = y[position_[i]];
}

}  // namespace stylewalk::math
