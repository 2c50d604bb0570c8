#include "haptic_exploration/learning/incremental_posterior.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>

namespace haptic_exploration {
namespace {
constexpr Eigen::Index kBlock = 512;
}  // namespace

IncrementalPosterior::IncrementalPosterior(int input_dim, GaussianProcessParams params)
    : gp_(input_dim, params) {
  Q_.resize(0, input_dim);
}

void IncrementalPosterior::reserve(std::size_t queries, std::size_t samples) {
  growRows(queries);
  growCols(samples);
}

void IncrementalPosterior::growRows(std::size_t rows) {
  const auto cap = static_cast<std::size_t>(V_.rows());
  if (rows <= cap) return;
  const auto c = static_cast<Eigen::Index>(std::max<std::size_t>({rows, 2 * cap, 64}));
  V_.conservativeResize(c, V_.cols());
  Q_.conservativeResize(c, Eigen::NoChange);
  var_.conservativeResize(c);
  ay_.conservativeResize(c);
  a1_.conservativeResize(c);
}

void IncrementalPosterior::growCols(std::size_t cols) {
  const auto cap = static_cast<std::size_t>(V_.cols());
  if (cols <= cap) return;
  const auto c = static_cast<Eigen::Index>(std::max<std::size_t>({cols, 2 * cap, 16}));
  V_.conservativeResize(Eigen::NoChange, c);
}

void IncrementalPosterior::addSample(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  growCols(gp_.size() + 1);  // before the GP changes, so a bad_alloc leaves both consistent
  gp_.add(x, y);             // throws (unchanged) on bad input or a failed pivot
  const auto n = static_cast<Eigen::Index>(gp_.size());
  const auto S = static_cast<Eigen::Index>(used_.size());
  if (S == 0) return;
  const auto L = gp_.choleskyLower();
  const double pivot = L(n - 1, n - 1);
  // New entry of every v_q: (k(x_q, x) - l.v_q) / pivot, with l the new factor row.
  auto col = V_.col(n - 1).head(S);
  gp_.kernelMatrix(Q_.topRows(S), x.transpose(), col);
  if (n > 1) {
    col.noalias() -= V_.topLeftCorner(S, n - 1) * L.row(n - 1).head(n - 1).transpose();
  }
  col /= pivot;
  const double zy = gp_.whitenedTargets()[n - 1];
  const double z1 = gp_.whitenedOnes()[n - 1];
  for (Eigen::Index q = 0; q < S; ++q) {  // one pass over the four arrays
    const double c = col[q];
    var_[q] -= c * c;
    ay_[q] += zy * c;
    a1_[q] += z1 * c;
  }
}

void IncrementalPosterior::setTarget(std::size_t i, double y) {
  const Eigen::VectorXd zy_old = gp_.whitenedTargets();
  gp_.setTarget(i, y);
  const auto n = static_cast<Eigen::Index>(gp_.size());
  const auto S = static_cast<Eigen::Index>(used_.size());
  const auto first = static_cast<Eigen::Index>(i);  // L^-1 e_i is zero above row i
  const Eigen::VectorXd dz = gp_.whitenedTargets().tail(n - first) - zy_old.tail(n - first);
  if (S > 0) ay_.head(S).noalias() += V_.block(0, first, S, n - first) * dz;
}

void IncrementalPosterior::removeLastSample() {
  const auto n = static_cast<Eigen::Index>(gp_.size());
  if (n == 0) throw std::logic_error("IncrementalPosterior: removeLastSample with no samples");
  const auto S = static_cast<Eigen::Index>(used_.size());
  const auto col = V_.col(n - 1).head(S);
  var_.head(S).array() += col.array().square();
  ay_.head(S) -= gp_.whitenedTargets()[n - 1] * col;
  a1_.head(S) -= gp_.whitenedOnes()[n - 1] * col;
  gp_.removeLast();
}

void IncrementalPosterior::computeSlot(std::size_t slot) {
  const auto s = static_cast<Eigen::Index>(slot);
  const auto n = static_cast<Eigen::Index>(gp_.size());
  const Eigen::VectorXd xq = Q_.row(s).transpose();
  Eigen::VectorXd v(n);
  gp_.kernelMatrix(gp_.inputs(), xq.transpose(), v);
  if (n > 0) gp_.choleskyLower().triangularView<Eigen::Lower>().solveInPlace(v);
  V_.row(s).head(n) = v.transpose();
  const double signal_var = gp_.params().signal_stddev * gp_.params().signal_stddev;
  var_[s] = signal_var - v.squaredNorm();
  ay_[s] = v.dot(gp_.whitenedTargets());
  a1_[s] = v.dot(gp_.whitenedOnes());
}

std::size_t IncrementalPosterior::addQuery(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != gp_.inputDim()) {
    throw std::invalid_argument("IncrementalPosterior: addQuery: x has dimension " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(gp_.inputDim()));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument("IncrementalPosterior: addQuery: x has a non-finite entry");
  }
  std::size_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    slot = used_.size();
    growRows(slot + 1);
    used_.push_back(0);
  }
  Q_.row(static_cast<Eigen::Index>(slot)) = x.transpose();
  computeSlot(slot);
  used_[slot] = 1;
  ++slots_in_use_;
  return slot;
}

void IncrementalPosterior::removeQuery(std::size_t slot) {
  if (!inUse(slot)) {
    throw std::invalid_argument("IncrementalPosterior: removeQuery: slot " +
                                std::to_string(slot) + " is not in use");
  }
  used_[slot] = 0;
  free_slots_.push_back(slot);
  --slots_in_use_;
}

void IncrementalPosterior::setQueries(const Eigen::Ref<const Eigen::MatrixXd>& Xq) {
  if (Xq.cols() != gp_.inputDim()) {
    throw std::invalid_argument("IncrementalPosterior: setQueries: Xq has " +
                                std::to_string(Xq.cols()) + " columns, expected " +
                                std::to_string(gp_.inputDim()));
  }
  if (!Xq.allFinite()) {
    throw std::invalid_argument("IncrementalPosterior: setQueries: Xq has a non-finite entry");
  }
  const Eigen::Index m = Xq.rows();
  growRows(static_cast<std::size_t>(m));
  used_.assign(static_cast<std::size_t>(m), 1);
  free_slots_.clear();
  slots_in_use_ = static_cast<std::size_t>(m);
  Q_.topRows(m) = Xq;
  const auto n = static_cast<Eigen::Index>(gp_.size());
  const double signal_var = gp_.params().signal_stddev * gp_.params().signal_stddev;
  if (n == 0) {
    var_.head(m).setConstant(signal_var);
    ay_.head(m).setZero();
    a1_.head(m).setZero();
    return;
  }
  const auto X = gp_.inputs();
  const auto L = gp_.choleskyLower();
  Eigen::MatrixXd block(n, kBlock);
  for (Eigen::Index start = 0; start < m; start += kBlock) {
    const Eigen::Index b = std::min(kBlock, m - start);
    auto K = block.leftCols(b);
    gp_.kernelMatrix(X, Xq.middleRows(start, b), K);
    L.triangularView<Eigen::Lower>().solveInPlace(K);
    V_.block(start, 0, b, n) = K.transpose();
    var_.segment(start, b) = (signal_var - K.colwise().squaredNorm().array()).transpose();
    ay_.segment(start, b).noalias() = K.transpose() * gp_.whitenedTargets();
    a1_.segment(start, b).noalias() = K.transpose() * gp_.whitenedOnes();
  }
}

double IncrementalPosterior::mean(std::size_t slot) const {
  assert(inUse(slot));
  const auto s = static_cast<Eigen::Index>(slot);
  const double m = gp_.priorMean();
  return m + ay_[s] - m * a1_[s];
}

double IncrementalPosterior::variance(std::size_t slot) const {
  assert(inUse(slot));
  return std::max(0.0, var_[static_cast<Eigen::Index>(slot)]);
}

Prediction IncrementalPosterior::prediction(std::size_t slot) const {
  return Prediction{mean(slot), variance(slot)};
}

}  // namespace haptic_exploration
