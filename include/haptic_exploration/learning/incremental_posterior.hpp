#pragma once
// The GP posterior of a changing set of query inputs, kept fresh after every training update
// without re-predicting (issue 3: predictions must stay fresh after every new haptic cell).
//
// For a query q let v_q = L^-1 k_q (L: Cholesky factor of K + sigma_n^2 I). Then
//   variance_q = sigma_exp^2 - |v_q|^2,   mean_q = m + v_q.(L^-1 y) - m v_q.(L^-1 1).
// Appending a training sample appends one row (l^T, pivot) to L, so each v_q gains exactly one
// entry, (k(x_q, x_new) - l.v_q) / pivot: the variance drops by its square (a rank-one term) and
// the two dot products gain one product each. All queries together cost one matrix-vector
// product V l, O(m n), instead of the O(m n^2) of a fresh predict. Changing a target changes only
// L^-1 y, by delta * L^-1 e_i: again one V u product.
//
// Precision: V is stored in float, everything else (the factor, L^-1 y, L^-1 1, the variance
// and mean terms) in double. The refresh reads all of V once per sample and is bound by memory
// bandwidth, so float halves its time. The price is the rounding of V's entries (relative
// 2^-24, |v_q| <= sigma_exp), which the next columns inherit through l.v_q. The products of V
// with weights are summed in double, but for one: with AVX2, a new sample's l.v_q (|l| <=
// sigma_exp) is summed in float within each row and group of four panels (64 products), then
// in double, since in double that pass is bound by the float -> double conversions rather
// than by its bytes; this rounding is a few float ulps of |l| |v_q| <= sigma_exp^2.
// Stated bounds, kMeanErrorBound_N and kVarianceErrorBound_N2 below, asserted by the tests
// against the all-double GaussianProcess::predict (sigma_exp = 1, targets within [0, 14] N, up
// to 1100 samples; worst measured 1.2e-5 N and 1.8e-7 N^2, on 70 clustered samples with
// repeated readings; 5e-6 N at 1100 samples). Queries computed from scratch (addQuery,
// setQueries) and the undo of the last sample are exact. GaussianProcess::predict itself stays
// all-double (1e-9 against sklearn).
//
// Memory: V is m x n floats (100k queries x 200 samples = 80 MB), kept in 16-column panels
// (detail/column_panels.hpp) so the one pass over it reads whole cache lines; queries are meant
// to be distinct appearance descriptors (ForcePredictor de-duplicates cells), not cells.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "haptic_exploration/learning/detail/column_panels.hpp"
#include "haptic_exploration/learning/gaussian_process.hpp"

namespace haptic_exploration {

class IncrementalPosterior {
 public:
  /// The stated error bounds of the kept posterior against a fresh all-double predict (the
  /// precision note above): mean [N] and variance [N^2].
  static constexpr double kMeanErrorBound_N = 5e-5;
  static constexpr double kVarianceErrorBound_N2 = 1e-6;

  /// @throw std::invalid_argument as GaussianProcess's constructor.
  explicit IncrementalPosterior(int input_dim, GaussianProcessParams params = {});

  const GaussianProcess& gp() const { return gp_; }

  // ---- training set --------------------------------------------------------------------------
  /// gp().add(x, y) and the rank-one refresh of every query, O(n^2 + m n).
  /// @throw as GaussianProcess::add (the posterior is left unchanged).
  void addSample(const Eigen::Ref<const Eigen::VectorXd>& x, double y);
  /// The same for a sample that is the mean of `readings` readings at x (GaussianProcess::add).
  void addSample(const Eigen::Ref<const Eigen::VectorXd>& x, double y, std::size_t readings);
  /// The k samples (rows of X, y) at once, e.g. the new cells of one haptic burst:
  /// gp().addBatch(X, y) and a rank-k refresh of every query that reads V once for all k
  /// samples, O(k n^2 + k m n) arithmetic but one pass over V (the single-sample refresh's cost
  /// is that pass). The same posterior as k addSample calls, to rounding (the new entries of V
  /// are solved in double from each other, not from their float copies).
  /// @throw as GaussianProcess::addBatch (the posterior is left unchanged).
  void addSamples(const Eigen::Ref<const Eigen::MatrixXd>& X,
                  const Eigen::Ref<const Eigen::VectorXd>& y);
  /// The same with readings[j] readings behind row j (GaussianProcess::addBatch).
  void addSamples(const Eigen::Ref<const Eigen::MatrixXd>& X,
                  const Eigen::Ref<const Eigen::VectorXd>& y,
                  const std::vector<std::size_t>& readings);
  /// gp().setTarget(i, y) and the refresh of every mean, O(n^2 + m n); variances do not change.
  void setTarget(std::size_t i, double y);
  /// gp().setTargets(indices, y) and one refresh of every mean for all of them, O(n^2 + m n).
  /// @throw as GaussianProcess::setTargets (the posterior is left unchanged).
  void setTargets(const std::vector<std::size_t>& indices, const std::vector<double>& y);
  /// gp().setReadings(indices, readings, y) and the refresh of every query: each changed count
  /// is a rank-one modification of the factor, whose rotations V's rows follow in one pass over
  /// its columns from that sample on (O(m (n - i))); the variances follow from the same pass,
  /// the means from one product with the new L^-1 y and L^-1 1. The same posterior as a fresh
  /// computation, to V's float rounding.
  /// @throw as GaussianProcess::setReadings (the posterior is left unchanged).
  void setReadings(const std::vector<std::size_t>& indices,
                   const std::vector<std::size_t>& readings, const std::vector<double>& y);
  /// Undo the last addSample, O(m + n^2) (used by benchmarks and what-if queries).
  void removeLastSample();

  // ---- queries -------------------------------------------------------------------------------
  /// Adds a query and returns its slot (slots of removed queries are reused), O(n^2).
  /// @throw std::invalid_argument if x has the wrong dimension or is not finite.
  std::size_t addQuery(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// Frees a slot; its values become meaningless. @throw std::invalid_argument if not in use.
  void removeQuery(std::size_t slot);
  /// Replaces all queries by the rows of Xq (slots 0..m-1), O(m n^2) (blocked triangular solve).
  void setQueries(const Eigen::Ref<const Eigen::MatrixXd>& Xq);
  /// Pre-allocates room for this many queries and samples, the GP's factor included (avoids
  /// copies while growing).
  void reserve(std::size_t queries, std::size_t samples);

  /// Number of slots in use, and the slot range (in use or free) [0, slotCount()).
  std::size_t queryCount() const { return slots_in_use_; }
  std::size_t slotCount() const { return used_.size(); }
  bool inUse(std::size_t slot) const { return slot < used_.size() && used_[slot]; }

  /// Posterior of a slot in use (no checks beyond an assert).
  Prediction prediction(std::size_t slot) const;
  double mean(std::size_t slot) const;
  double variance(std::size_t slot) const;
  /// mean(slot) and variance(slot) of every slot [0, slotCount()) at once, vectorised (entries of
  /// free slots are meaningless); mean and variance are resized to slotCount().
  void predictions(Eigen::VectorXd& mean, Eigen::VectorXd& variance) const;
  Eigen::VectorXd queryInput(std::size_t slot) const {
    return Q_.row(static_cast<Eigen::Index>(slot)).transpose();
  }

 private:
  void growRows(std::size_t rows);
  void growCols(std::size_t cols);
  void computeSlot(std::size_t slot);
  // acc[q] += sum_j V(first_row + q, j) * weights[j] over the panels
  // [first_panel, weights.size() / 16), in double.
  void accumulateProducts(const std::vector<double>& weights, std::size_t first_panel,
                          std::size_t first_row, std::size_t rows, double* acc) const;
  // acc[q] += l . v_(first_row + q) for a new factor row l (|l| <= sigma_exp): with AVX2 the
  // products are summed in float within each row and group of four panels (the precision note
  // above), else as accumulateProducts.
  void accumulateFactorRowProducts(const std::vector<double>& l, std::size_t first_row,
                                   std::size_t rows, double* acc) const;
  // terms[q] += sum_j V(q, j) * weights[j] for every slot q, over the panels from first_panel.
  void addProducts(const std::vector<double>& weights, std::size_t first_panel,
                   Eigen::VectorXd& terms) const;

  GaussianProcess gp_;
  // V: row q = v_q^T (slot capacity x sample capacity).
  detail::ColumnPanels V_;
  Eigen::VectorXd var_;  // sigma_exp^2 - |v_q|^2
  Eigen::VectorXd ay_;   // v_q . (L^-1 y)
  Eigen::VectorXd a1_;   // v_q . (L^-1 1)
  // Column n - 1 of V in double, so removeLastSample undoes addSample exactly (valid until
  // the next removeLastSample).
  Eigen::VectorXd last_column_;
  bool last_column_valid_ = false;
  Eigen::MatrixXd Q_;  // query inputs, one a row (slot capacity x d)
  std::vector<char> used_;
  std::vector<std::size_t> free_slots_;
  std::size_t slots_in_use_ = 0;
};

}  // namespace haptic_exploration
