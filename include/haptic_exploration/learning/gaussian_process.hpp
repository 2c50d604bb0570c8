#pragma once
// Gaussian Process regression of the force to pass through an obstacle from its appearance
// (paper Sec. 4.4): exponential kernel eq. (19), prior mean = mean of the training targets,
// latent predictive variance, differential entropy eq. (13).
//
// The Cholesky factor L of K + sigma_n^2 I is kept incrementally: `add` appends one row
// (a triangular solve, O(n^2)); `setTarget` re-solves L^-1 y with the existing factor
// (O(n^2)); `fit` factorises from scratch with Eigen's LLT. All three give the same model to
// rounding (tests check 1e-9).
//
// Repeated inputs: a sample may stand for r readings at one input, with the mean of their
// targets as its target. Its noise is then sigma_n^2 / r on the diagonal, and it weighs r in
// the prior mean. That is exact: as a function of the latent f(x), the product of r Gaussian
// likelihoods N(y_j | f(x), sigma_n^2) is proportional to N(mean y | f(x), sigma_n^2 / r), so
// the posterior everywhere is the one of the r separate samples, in O(1) storage instead of
// O(r^2). A reading joining a sample changes one diagonal entry: a rank-one modification of
// the factor (`setReadings`), O(n (n - i)) for sample i.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"

namespace haptic_exploration {

/// Fixed hyper-parameters (Table 3); the paper does not optimise them online.
struct GaussianProcessParams {
  double noise_variance = 0.1;  ///< sigma_n^2 [N^2], added to the training diagonal only
  double signal_stddev = 1.0;   ///< sigma_exp [N]
  double lengthscale = 1.0;     ///< l_exp; K = sigma_exp^2 * exp(-||x - x'|| / l_exp^2)  (eq. 19)

  /// Empty if valid, else a message naming the bad field (all must be finite and > 0).
  std::string validate() const;
};

/// The config keys of GaussianProcessParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, GaussianProcessParams& p) {
  v("noise_variance", p.noise_variance);
  v("signal_stddev", p.signal_stddev);
  v("lengthscale", p.lengthscale);
}

/// Predictive distribution of the latent force at one input.
struct Prediction {
  double mean = 0.0;      ///< mu_F [N]
  double variance = 0.0;  ///< sigma_F^2 [N^2], latent (without sigma_n^2)
  /// Differential entropy eq. (13): 0.5 * log(2 pi e variance) [nat]; -inf for variance 0.
  double entropy() const;
};

class GaussianProcess {
 public:
  /// Largest |target| accepted: a finite target near the double range (1e308) overflows
  /// L^-1 y, the prior mean's sum and eq. (12)'s sums to Inf and the predictions to NaN; at
  /// 1e150 each such sum, and the square of any of its terms, stays finite for any sample
  /// count that fits in memory (forces are tens of newtons).
  static constexpr double kMaxAbsTarget = 1e150;

  /// @throw std::invalid_argument if input_dim < 1 or params.validate() fails.
  explicit GaussianProcess(int input_dim, GaussianProcessParams params = {});

  /// Appends the sample (x, y): one new row of the Cholesky factor, O(n^2).
  /// @throw std::invalid_argument if x has the wrong dimension or x / y is not finite, , or if
  ///        |y| > 1e150 (a finite target near the double range, e.g. 1e308, would overflow the
  ///        posterior to Inf and the predictions to NaN); the model is left unchanged.
  /// @throw std::runtime_error if the extended factor has a non-positive pivot (the model is
  ///        left unchanged).
  void add(const Eigen::Ref<const Eigen::VectorXd>& x, double y);
  /// The same for a sample that is the mean y of `readings` readings at x (noise
  /// sigma_n^2 / readings, weight `readings` in the prior mean).
  /// @throw std::invalid_argument as add, or if readings == 0; std::runtime_error as add.
  void add(const Eigen::Ref<const Eigen::VectorXd>& x, double y, std::size_t readings);

  /// Appends the k samples (rows of X, y) at once: the same model as k calls of add, to
  /// rounding: B = L^-1 K(X_old, X) (solveLowerColumns: the factor read once) and an LLT of the
  /// k x k Schur complement K(X, X) + sigma_n^2 I - B^T B, O(k n^2 + k^3).
  /// @throw std::invalid_argument as add (any row), or on a dimension mismatch;
  ///        std::runtime_error if the LLT fails. In both cases the model is left unchanged.
  void addBatch(const Eigen::Ref<const Eigen::MatrixXd>& X,
                const Eigen::Ref<const Eigen::VectorXd>& y);
  /// The same with readings[j] readings behind row j (see add).
  /// @throw std::invalid_argument as addBatch, if readings.size() != y.size() or a count is 0;
  ///        std::runtime_error as addBatch.
  void addBatch(const Eigen::Ref<const Eigen::MatrixXd>& X,
                const Eigen::Ref<const Eigen::VectorXd>& y,
                const std::vector<std::size_t>& readings);

  /// Replaces the target of sample i (its cell's fused force changed); the factor is kept, the
  /// prior mean and L^-1 y are re-solved, O(n^2).
  /// @throw std::invalid_argument if i >= size(), y is not finite or |y| > 1e150 (the
  ///        model is left unchanged).
  void setTarget(std::size_t i, double y);

  /// Replaces the targets of samples indices[j] by y[j] (an index twice: the last value wins)
  /// with one re-solve of L^-1 y, O(n^2 + k).
  /// @throw std::invalid_argument as setTarget or on a size mismatch (the model is left
  ///        unchanged).
  void setTargets(const std::vector<std::size_t>& indices, const std::vector<double>& y);

  /// One rank-one modification of the factor, L' L'^T = L L^T + sign x x^T with x zero above
  /// row `first`, as the rotations of the standard update / downdate recurrence: for column
  /// k = first + j, c[j] = L'(k, k) / L(k, k) and s[j] = x_k / L(k, k). The rows of any matrix
  /// B that extends the factor ([L; B] the factor of [A, C; C^T, D]) follow with their own
  /// state t (0 at k = first): B'(q, k) = (B(q, k) + sign s[j] t) / c[j], then
  /// t = c[j] t - s[j] B'(q, k). IncrementalPosterior applies them to its V = (L^-1 K_q)^T.
  struct FactorRotation {
    std::size_t first = 0;
    double sign = 1.0;
    std::vector<double> c, s;
  };
  /// Sets the reading counts and targets of samples indices[j] (a reading joined a sample of
  /// repeated inputs: its count and mean changed). Each changed count changes the sample's
  /// noise sigma_n^2 / readings, one rank-one modification of the factor, O(n (n - i)); its
  /// rotations are appended to `rotations` if given. An index twice: the last values win.
  /// @throw std::invalid_argument as setTargets, on a size mismatch or a count of 0 (the model
  ///        is left unchanged); std::runtime_error if a modified pivot is not positive (the
  ///        factor of the unchanged samples is computed afresh: the model is left as it was, to
  ///        rounding). In both cases nothing is appended.
  void setReadings(const std::vector<std::size_t>& indices,
                   const std::vector<std::size_t>& readings, const std::vector<double>& y,
                   std::vector<FactorRotation>* rotations = nullptr);
  /// Readings behind sample i (1 unless given to add / addBatch / setReadings).
  std::size_t readings(std::size_t i) const { return readings_[i]; }

  /// Replaces the training set with X (n x d, one sample a row) and y; factorises with LLT.
  /// @throw std::invalid_argument on a dimension mismatch, non-finite values or a target
  ///        with |y| > 1e150 (the model is left unchanged).
  /// @throw std::runtime_error if LLT fails (the model is left unchanged).
  void fit(const Eigen::Ref<const Eigen::MatrixXd>& X, const Eigen::Ref<const Eigen::VectorXd>& y);

  /// Number of training samples n.
  std::size_t size() const;

  /// Posterior at x. With no data: mean 0, variance sigma_exp^2.
  /// @throw std::invalid_argument if x has the wrong dimension or is not finite.
  Prediction predict(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// Posterior at every row of Xq (m x d); mean and variance are resized to m. Blocked, so the
  /// memory is O(n * block) whatever m is.
  /// @throw std::invalid_argument if Xq has the wrong number of columns or non-finite entries.
  void predict(const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
               Eigen::VectorXd& variance) const;

  // ---- read-only internals, for IncrementalPosterior and tests --------------------------------
  int inputDim() const { return input_dim_; }
  const GaussianProcessParams& params() const { return params_; }
  /// Prior mean m = mean of the training targets, each weighted by its readings (the mean of
  /// all readings; 0 with no data) [N].
  double priorMean() const { return prior_mean_; }
  /// Kernel eq. (19) between two inputs (no checks).
  double kernel(const Eigen::Ref<const Eigen::VectorXd>& a,
                const Eigen::Ref<const Eigen::VectorXd>& b) const;
  /// out(i, j) = K(A.row(i), B.row(j)) (eq. 19) for A (p x d) and B (q x d); out must be p x q.
  /// Vectorised over the rows of A (one contiguous column per input dimension).
  void kernelMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                    Eigen::Ref<Eigen::MatrixXd> out) const;
  /// Training inputs, row i = sample i (n x d view).
  Eigen::Ref<const Eigen::MatrixXd> inputs() const;
  /// Training targets (n).
  Eigen::Ref<const Eigen::VectorXd> targets() const;
  /// Lower Cholesky factor L of K + sigma_n^2 I (n x n view; only the lower triangle is valid).
  Eigen::Ref<const Eigen::MatrixXd> choleskyLower() const;
  /// L^-1 y and L^-1 1 (n each): the mean at a query q is m + v_q.(L^-1 y) - m v_q.(L^-1 1)
  /// with v_q = L^-1 k_q, so both are kept up to date.
  Eigen::Ref<const Eigen::VectorXd> whitenedTargets() const;
  Eigen::Ref<const Eigen::VectorXd> whitenedOnes() const;
  /// Solves L z = b in place (b: n entries), O(n^2): z = L^-1 b, e.g. v = L^-1 k_x. Uses an
  /// AVX2 + FMA forward substitution when the CPU has it (chosen at run time), else Eigen's.
  void solveLower(Eigen::Ref<Eigen::VectorXd> b) const;
  /// The same for every column of B (n x k), reading the factor once for all of them (the
  /// AVX2 path walks it in 8-column strips and solves every column against a strip while the
  /// strip is in the cache); the same results as solveLower on each column.
  void solveLowerColumns(Eigen::Ref<Eigen::MatrixXd> B) const;
  /// Weights alpha = (K + sigma_n^2 I)^-1 (y - m 1) (n), solved on each call, O(n^2).
  Eigen::VectorXd weights() const;

  /// Removes the most recently added sample in O(n) (the factor's last row is dropped; the
  /// others do not depend on it). Used to undo an `add`.
  /// @throw std::logic_error if size() == 0.
  void removeLast();

  /// Pre-allocates room for n samples (never shrinks); `add` otherwise grows the storage by
  /// doubling, which copies the n x n factor. @throw std::bad_alloc.
  void reserve(std::size_t n);

 private:
  /// The parameters a failed factorisation points to, for its message.
  std::string conditioningHint() const;
  void updatePriorMean();
  /// The factor of the current samples from scratch (Eigen's LLT).
  void refactorise();
  void checkInput(const Eigen::Ref<const Eigen::VectorXd>& x, const char* what) const;
  /// The checks setTargets and setReadings share: indices in range, targets finite and within
  /// kMaxAbsTarget; `what` names the caller in the message.
  void checkIndexedTargets(const std::vector<std::size_t>& indices, const std::vector<double>& y,
                           const char* what) const;
  double noiseOf(std::size_t readings) const {
    return params_.noise_variance / static_cast<double>(readings);
  }

  int input_dim_;
  GaussianProcessParams params_;
  double inv_length2_;  // 1 / l_exp^2
  double signal_var_;   // sigma_exp^2
  std::size_t n_ = 0;
  // Storage with capacity (amortised doubling); only the leading n rows / columns are valid.
  Eigen::MatrixXd X_;  // capacity x d
  Eigen::VectorXd y_;
  std::vector<std::size_t> readings_;  // n entries
  Eigen::MatrixXd L_;                  // capacity x capacity, lower triangle
  Eigen::VectorXd zy_, z1_;
  double prior_mean_ = 0.0;
};

}  // namespace haptic_exploration
