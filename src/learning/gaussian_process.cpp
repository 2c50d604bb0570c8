#include "haptic_exploration/learning/gaussian_process.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/x86_kernels.hpp"

namespace haptic_exploration {
namespace {

constexpr double kTwoPiE = 2.0 * 3.14159265358979323846 * 2.71828182845904523536;
// Queries are processed in blocks so batch predict needs O(n * block) memory for any m.
constexpr Eigen::Index kPredictBlock = 512;

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

constexpr double kMaxAbsTarget = GaussianProcess::kMaxAbsTarget;

void checkTarget(double y, const char* what) {
  if (!(std::abs(y) <= kMaxAbsTarget)) {
    std::ostringstream msg;
    msg << "GaussianProcess: " << what << " = " << y << " is beyond +-" << kMaxAbsTarget
        << " (the posterior would overflow)";
    throw std::invalid_argument(msg.str());
  }
}

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
// Forward substitution L x = b in place (L: the k x k lower triangle of a column-major matrix
// with leading dimension ld), AVX2 + FMA, chosen at run time (the library is built for baseline
// x86-64, where Eigen's solve runs on SSE2 without FMA). Column blocks of 8: the block's small
// triangle is solved by scalar substitution, then the rows below subtract the block's 8
// columns, 16 rows at a time (8 independent FMA chains). All in double: only the order of the
// additions differs from Eigen's blocked solve. Each new training sample needs one such solve
// (the new Cholesky row), which streams the whole triangle (4 MB at n = 1000).
// With several right-hand sides (nrhs columns of b, leading dimension ldb) each 8-column strip
// of L is read from memory once and from the cache for the other columns.
__attribute__((target("avx2,fma"))) void forwardSubstituteAvx2(const double* L, Eigen::Index ld,
                                                               Eigen::Index k, double* b0,
                                                               Eigen::Index nrhs = 1,
                                                               Eigen::Index ldb = 0) {
  constexpr Eigen::Index kCols = 8;
  for (Eigen::Index j0 = 0; j0 < k; j0 += kCols) {
    for (Eigen::Index r = 0; r < nrhs; ++r) {
      double* const b = b0 + r * ldb;
      const Eigen::Index jb = std::min(kCols, k - j0);
      for (Eigen::Index j = j0; j < j0 + jb; ++j) {
        const double* col = L + j * ld;
        b[j] /= col[j];
        for (Eigen::Index i = j + 1; i < j0 + jb; ++i) b[i] -= col[i] * b[j];
      }
      Eigen::Index i = j0 + jb;
      if (jb == kCols) {
        const double* c[kCols];
        __m256d x[kCols];
        for (Eigen::Index t = 0; t < kCols; ++t) {
          c[t] = L + (j0 + t) * ld;
          x[t] = _mm256_set1_pd(b[j0 + t]);
        }
        for (; i + 16 <= k; i += 16) {
          __m256d a[4], e[4];
          for (int r = 0; r < 4; ++r) {
            a[r] = _mm256_mul_pd(_mm256_loadu_pd(c[0] + i + 4 * r), x[0]);
            e[r] = _mm256_mul_pd(_mm256_loadu_pd(c[4] + i + 4 * r), x[4]);
          }
          for (int t = 1; t < 4; ++t) {
            for (int r = 0; r < 4; ++r) {
              a[r] = _mm256_fmadd_pd(_mm256_loadu_pd(c[t] + i + 4 * r), x[t], a[r]);
              e[r] = _mm256_fmadd_pd(_mm256_loadu_pd(c[t + 4] + i + 4 * r), x[t + 4], e[r]);
            }
          }
          for (int r = 0; r < 4; ++r) {
            double* out = b + i + 4 * r;
            _mm256_storeu_pd(out, _mm256_sub_pd(_mm256_loadu_pd(out), _mm256_add_pd(a[r], e[r])));
          }
        }
      }
      for (; i < k; ++i) {
        double sum = 0.0;
        for (Eigen::Index t = 0; t < jb; ++t) sum += L[i + (j0 + t) * ld] * b[j0 + t];
        b[i] -= sum;
      }
    }
  }
}
#endif

#if defined(HAPTIC_EXPLORATION_X86_KERNELS) && defined(__GLIBC__)
#define HAPTIC_EXPLORATION_LIBMVEC 1
#pragma GCC push_options
#pragma GCC target("avx2,fma")
// glibc's vector math library (libmvec, linked through libm's AS_NEEDED): exp of four doubles,
// AVX2 variant of the x86-64 vector function ABI, accurate to 4 ulp.
extern "C" __m256d _ZGVdN4v_exp(__m256d x);
#pragma GCC pop_options

// Kernel eq. (19) for p x d inputs A (column-major, leading dimension lda) against one input b
// (d entries): out[i] = signal_var * exp(-||A_i - b|| * inv_length2), four rows at a time. The
// same arithmetic as the Eigen path (sum of squares, sqrt, exp) with AVX2 and libmvec's exp.
__attribute__((target("avx2,fma"))) void kernelColumnAvx2(const double* A, Eigen::Index lda,
                                                          Eigen::Index p, const double* b,
                                                          Eigen::Index d, double signal_var,
                                                          double inv_length2, double* out) {
  const __m256d scale = _mm256_set1_pd(-inv_length2);
  const __m256d sv = _mm256_set1_pd(signal_var);
  Eigen::Index i = 0;
  for (; i + 4 <= p; i += 4) {
    __m256d s = _mm256_setzero_pd();
    for (Eigen::Index k = 0; k < d; ++k) {
      const __m256d t = _mm256_sub_pd(_mm256_loadu_pd(A + i + k * lda), _mm256_set1_pd(b[k]));
      s = _mm256_fmadd_pd(t, t, s);
    }
    const __m256d e = _ZGVdN4v_exp(_mm256_mul_pd(_mm256_sqrt_pd(s), scale));
    _mm256_storeu_pd(out + i, _mm256_mul_pd(e, sv));
  }
  for (; i < p; ++i) {
    double s = 0.0;
    for (Eigen::Index k = 0; k < d; ++k) {
      const double t = A[i + k * lda] - b[k];
      s += t * t;
    }
    out[i] = signal_var * std::exp(-inv_length2 * std::sqrt(s));
  }
}
#endif

const bool kAvx2 = detail::cpuHasAvx2Fma();

// %g keeps tiny and huge values readable (std::to_string prints 1e-200 as 0.000000).
std::string formatValue(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

void GaussianProcess::solveLowerColumns(Eigen::Ref<Eigen::MatrixXd> B) const {
  const auto k = static_cast<Eigen::Index>(n_);
  assert(B.rows() == k);
  if (k == 0 || B.cols() == 0) return;
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  if (kAvx2) {
    forwardSubstituteAvx2(L_.data(), L_.outerStride(), k, B.data(), B.cols(), B.outerStride());
    return;
  }
#endif
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(B);
}

void GaussianProcess::solveLower(Eigen::Ref<Eigen::VectorXd> b) const {
  const auto k = static_cast<Eigen::Index>(n_);
  assert(b.size() == k);
  if (k == 0) return;
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  if (kAvx2) {
    forwardSubstituteAvx2(L_.data(), L_.outerStride(), k, b.data());
    return;
  }
#endif
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(b);
}

std::string GaussianProcessParams::validate() const {
  if (!positiveFinite(noise_variance)) {
    return "GaussianProcessParams.noise_variance must be finite and > 0, got " +
           std::to_string(noise_variance);
  }
  if (!positiveFinite(signal_stddev)) {
    return "GaussianProcessParams.signal_stddev must be finite and > 0, got " +
           std::to_string(signal_stddev);
  }
  if (!positiveFinite(lengthscale)) {
    return "GaussianProcessParams.lengthscale must be finite and > 0, got " +
           std::to_string(lengthscale);
  }
  // The kernel uses sigma_exp^2 and 1 / l_exp^2: an overflow there makes K NaN (0 * Inf on the
  // diagonal) and the factorisation fail without saying why.
  if (!std::isfinite(signal_stddev * signal_stddev)) {
    return "GaussianProcessParams.signal_stddev = " + formatValue(signal_stddev) +
           " is too large: signal_stddev^2 overflows";
  }
  if (!std::isfinite(1.0 / (lengthscale * lengthscale))) {
    return "GaussianProcessParams.lengthscale = " + formatValue(lengthscale) +
           " is too small: 1 / lengthscale^2 overflows";
  }
  return {};
}

double Prediction::entropy() const {
  if (variance <= 0.0) return -std::numeric_limits<double>::infinity();
  return 0.5 * std::log(kTwoPiE * variance);
}

GaussianProcess::GaussianProcess(int input_dim, GaussianProcessParams params)
    : input_dim_(input_dim), params_(params), inv_length2_(0.0), signal_var_(0.0) {
  if (input_dim < 1) {
    throw std::invalid_argument("GaussianProcess: input_dim must be >= 1, got " +
                                std::to_string(input_dim));
  }
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("GaussianProcess: " + error);
  inv_length2_ = 1.0 / (params.lengthscale * params.lengthscale);
  signal_var_ = params.signal_stddev * params.signal_stddev;
  X_.resize(0, input_dim_);
}

void GaussianProcess::checkInput(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const char* what) const {
  if (x.size() != input_dim_) {
    throw std::invalid_argument(std::string("GaussianProcess: ") + what + " has dimension " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(input_dim_));
  }
  if (!x.allFinite()) {
    throw std::invalid_argument(std::string("GaussianProcess: ") + what +
                                " has a non-finite entry");
  }
}

double GaussianProcess::kernel(const Eigen::Ref<const Eigen::VectorXd>& a,
                               const Eigen::Ref<const Eigen::VectorXd>& b) const {
  // eq. (19): the Euclidean distance (not its square) over l_exp^2, as the paper writes it.
  return signal_var_ * std::exp(-(a - b).norm() * inv_length2_);
}

void GaussianProcess::kernelMatrix(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                   const Eigen::Ref<const Eigen::MatrixXd>& B,
                                   Eigen::Ref<Eigen::MatrixXd> out) const {
  assert(A.cols() == input_dim_ && B.cols() == input_dim_);
  assert(out.rows() == A.rows() && out.cols() == B.rows());
#if defined(HAPTIC_EXPLORATION_LIBMVEC)
  if (kAvx2) {
    // One column of out at a time (the refresh's case is a single column: m queries against
    // the new sample), four rows per step.
    Eigen::VectorXd b(input_dim_);
    for (Eigen::Index j = 0; j < B.rows(); ++j) {
      b = B.row(j).transpose();
      kernelColumnAvx2(A.data(), A.outerStride(), A.rows(), b.data(), input_dim_, signal_var_,
                       inv_length2_, out.col(j).data());
    }
    return;
  }
#endif
  // Squared distances accumulated one input dimension at a time: every inner loop runs over a
  // contiguous column, so the subtraction, sqrt and exp vectorise (Eigen's packet exp).
  out.setZero();
  for (Eigen::Index k = 0; k < input_dim_; ++k) {
    const auto a = A.col(k).array();
    for (Eigen::Index j = 0; j < B.rows(); ++j) out.col(j).array() += (a - B(j, k)).square();
  }
  out = (signal_var_ * (-inv_length2_ * out.array().sqrt()).exp()).matrix();
}

std::string GaussianProcess::conditioningHint() const {
  // K + sigma_n^2 I has eigenvalues >= sigma_n^2 in exact arithmetic; it fails to factor when
  // sigma_n^2 is below the rounding of the kernel's entries (~1e-16 sigma_exp^2 per sample).
  return "GaussianProcessParams.noise_variance = " + formatValue(params_.noise_variance) +
         " is too small against signal_stddev^2 = " + formatValue(signal_var_) +
         " (lengthscale = " + formatValue(params_.lengthscale) +
         "); a noise_variance far above 1e-16 signal_stddev^2 keeps it factorable";
}

void GaussianProcess::reserve(std::size_t n) {
  const auto cap = static_cast<std::size_t>(L_.rows());
  if (n <= cap) return;
  const std::size_t new_cap = std::max<std::size_t>({n, 2 * cap, 16});
  const auto c = static_cast<Eigen::Index>(new_cap);
  const auto k = static_cast<Eigen::Index>(n_);
  Eigen::MatrixXd X(c, input_dim_);
  X.topRows(k) = X_.topRows(k);
  X_.swap(X);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(c, c);
  L.topLeftCorner(k, k) = L_.topLeftCorner(k, k);
  L_.swap(L);
  for (Eigen::VectorXd* v : {&y_, &zy_, &z1_}) {
    Eigen::VectorXd w(c);
    w.head(k) = v->head(k);
    v->swap(w);
  }
}

void GaussianProcess::updatePriorMean() {
  // The mean of all readings: sample i stands for readings_[i] of them.
  double sum = 0.0, count = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    const auto r = static_cast<double>(readings_[i]);
    sum += r * y_[static_cast<Eigen::Index>(i)];
    count += r;
  }
  prior_mean_ = n_ > 0 ? sum / count : 0.0;
}

Eigen::VectorXd GaussianProcess::weights() const {
  // alpha = L^-T (L^-1 y - m L^-1 1) = (K + sigma_n^2 I)^-1 (y - m 1). Nothing else needs it
  // (predict uses v = L^-1 k_x), so add and setTarget skip this second O(n^2) solve.
  const auto k = static_cast<Eigen::Index>(n_);
  Eigen::VectorXd alpha = zy_.head(k) - prior_mean_ * z1_.head(k);
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().transpose().solveInPlace(alpha);
  return alpha;
}

void GaussianProcess::add(const Eigen::Ref<const Eigen::VectorXd>& x, double y) { add(x, y, 1); }

void GaussianProcess::add(const Eigen::Ref<const Eigen::VectorXd>& x, double y,
                          std::size_t readings) {
  checkInput(x, "add: x");
  if (readings == 0) throw std::invalid_argument("GaussianProcess: add: readings must be >= 1");
  if (!std::isfinite(y)) throw std::invalid_argument("GaussianProcess: add: y is not finite");
  checkTarget(y, "add: y");
  const auto k = static_cast<Eigen::Index>(n_);
  reserve(n_ + 1);
  // New factor row l = L^-1 k_x, pivot^2 = k(x,x) + sigma_n^2 - |l|^2 (>= sigma_n^2 in exact
  // arithmetic, so a near-duplicate input is fine; a failure means numerical trouble).
  Eigen::VectorXd l(k);
  kernelMatrix(X_.topRows(k), x.transpose(), l);
  solveLower(l);
  const double pivot2 = signal_var_ + noiseOf(readings) - l.squaredNorm();
  if (!(pivot2 > 0.0) || !std::isfinite(pivot2)) {
    throw std::runtime_error(
        "GaussianProcess: add: Cholesky extension failed (pivot^2 = " + formatValue(pivot2) +
        " at sample " + std::to_string(n_) +
        "); K + sigma_n^2 I is not numerically positive definite: " + conditioningHint());
  }
  const double pivot = std::sqrt(pivot2);
  X_.row(k) = x.transpose();
  y_[k] = y;
  L_.row(k).head(k) = l.transpose();
  L_(k, k) = pivot;
  // The leading entries of L^-1 y and L^-1 1 do not change; only the new one is solved.
  zy_[k] = (y - l.dot(zy_.head(k))) / pivot;
  z1_[k] = (1.0 - l.dot(z1_.head(k))) / pivot;
  readings_.push_back(readings);
  ++n_;
  updatePriorMean();
}

void GaussianProcess::addBatch(const Eigen::Ref<const Eigen::MatrixXd>& X,
                               const Eigen::Ref<const Eigen::VectorXd>& y) {
  addBatch(
      X, y,
      std::vector<std::size_t>(static_cast<std::size_t>(std::max<Eigen::Index>(0, y.size())), 1));
}

void GaussianProcess::addBatch(const Eigen::Ref<const Eigen::MatrixXd>& X,
                               const Eigen::Ref<const Eigen::VectorXd>& y,
                               const std::vector<std::size_t>& readings) {
  if (X.cols() != input_dim_ || X.rows() != y.size()) {
    throw std::invalid_argument("GaussianProcess: addBatch: X is " + std::to_string(X.rows()) +
                                " x " + std::to_string(X.cols()) + " and y has " +
                                std::to_string(y.size()) + " entries, expected k x " +
                                std::to_string(input_dim_) + " and k");
  }
  const Eigen::Index kb = X.rows();
  if (readings.size() != static_cast<std::size_t>(kb)) {
    throw std::invalid_argument("GaussianProcess: addBatch: " + std::to_string(readings.size()) +
                                " reading counts for " + std::to_string(kb) + " samples");
  }
  for (Eigen::Index j = 0; j < kb; ++j) {
    if (readings[static_cast<std::size_t>(j)] == 0) {
      throw std::invalid_argument("GaussianProcess: addBatch: readings must be >= 1");
    }
    checkInput(X.row(j).transpose(), "addBatch: x");
    if (!std::isfinite(y[j]))
      throw std::invalid_argument("GaussianProcess: addBatch: y is not finite");
    checkTarget(y[j], "addBatch: y");
  }
  if (kb == 0) return;
  const auto k = static_cast<Eigen::Index>(n_);
  reserve(n_ + static_cast<std::size_t>(kb));
  // [L 0; B^T S] is the factor of the extended matrix: B = L^-1 K(X_old, X) and S S^T the
  // Schur complement K(X, X) + sigma_n^2 I - B^T B.
  Eigen::MatrixXd B(k, kb);
  kernelMatrix(X_.topRows(k), X, B);
  solveLowerColumns(B);
  Eigen::MatrixXd schur(kb, kb);
  kernelMatrix(X, X, schur);
  for (Eigen::Index j = 0; j < kb; ++j)
    schur(j, j) += noiseOf(readings[static_cast<std::size_t>(j)]);
  if (k > 0) schur.noalias() -= B.transpose() * B;
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(schur);
  if (llt.info() != Eigen::Success || !llt.matrixLLT().allFinite()) {
    throw std::runtime_error(
        "GaussianProcess: addBatch: Cholesky extension failed at samples " + std::to_string(n_) +
        ".." + std::to_string(n_ + kb - 1) +
        "; K + sigma_n^2 I is not numerically positive definite: " + conditioningHint());
  }
  X_.middleRows(k, kb) = X;
  y_.segment(k, kb) = y;
  L_.block(k, 0, kb, k) = B.transpose();
  L_.block(k, k, kb, kb).triangularView<Eigen::Lower>() = llt.matrixL();
  // The leading entries of L^-1 y and L^-1 1 do not change; the k new ones solve with S.
  Eigen::VectorXd zy = y, z1 = Eigen::VectorXd::Ones(kb);
  if (k > 0) {
    zy.noalias() -= B.transpose() * zy_.head(k);
    z1.noalias() -= B.transpose() * z1_.head(k);
  }
  llt.matrixL().solveInPlace(zy);
  llt.matrixL().solveInPlace(z1);
  zy_.segment(k, kb) = zy;
  z1_.segment(k, kb) = z1;
  readings_.insert(readings_.end(), readings.begin(), readings.end());
  n_ += static_cast<std::size_t>(kb);
  updatePriorMean();
}

void GaussianProcess::removeLast() {
  if (n_ == 0) throw std::logic_error("GaussianProcess: removeLast on an empty model");
  --n_;
  readings_.pop_back();
  updatePriorMean();
}

void GaussianProcess::checkIndexedTargets(const std::vector<std::size_t>& indices,
                                          const std::vector<double>& y, const char* what) const {
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (indices[j] >= n_) {
      throw std::invalid_argument(std::string("GaussianProcess: ") + what + ": index " +
                                  std::to_string(indices[j]) + " out of range (size " +
                                  std::to_string(n_) + ")");
    }
    if (!std::isfinite(y[j])) {
      throw std::invalid_argument(std::string("GaussianProcess: ") + what + ": y is not finite");
    }
    checkTarget(y[j], (std::string(what) + ": y").c_str());
  }
}

void GaussianProcess::setTarget(std::size_t i, double y) { setTargets({i}, {y}); }

void GaussianProcess::setTargets(const std::vector<std::size_t>& indices,
                                 const std::vector<double>& y) {
  if (indices.size() != y.size()) {
    throw std::invalid_argument("GaussianProcess: setTargets: " + std::to_string(indices.size()) +
                                " indices but " + std::to_string(y.size()) + " targets");
  }
  checkIndexedTargets(indices, y, "setTargets");
  if (indices.empty()) return;
  const auto k = static_cast<Eigen::Index>(n_);
  for (std::size_t j = 0; j < indices.size(); ++j) y_[static_cast<Eigen::Index>(indices[j])] = y[j];
  zy_.head(k) = y_.head(k);
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(zy_.head(k));
  updatePriorMean();
}

void GaussianProcess::refactorise() {
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::MatrixXd K(n, n);
  kernelMatrix(X_.topRows(n), X_.topRows(n), K);
  for (Eigen::Index i = 0; i < n; ++i) K(i, i) += noiseOf(readings_[static_cast<std::size_t>(i)]);
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(K);
  L_.topLeftCorner(n, n).triangularView<Eigen::Lower>() = llt.matrixL();
}

void GaussianProcess::setReadings(const std::vector<std::size_t>& indices,
                                  const std::vector<std::size_t>& readings,
                                  const std::vector<double>& y,
                                  std::vector<FactorRotation>* rotations) {
  if (indices.size() != readings.size() || indices.size() != y.size()) {
    throw std::invalid_argument("GaussianProcess: setReadings: " + std::to_string(indices.size()) +
                                " indices, " + std::to_string(readings.size()) +
                                " reading counts and " + std::to_string(y.size()) + " targets");
  }
  checkIndexedTargets(indices, y, "setReadings");
  for (const std::size_t r : readings) {
    if (r == 0) throw std::invalid_argument("GaussianProcess: setReadings: readings must be >= 1");
  }
  if (indices.empty()) return;
  // The last values of an index win; the modifications go in in index order.
  std::vector<std::pair<std::size_t, std::size_t>> changes;  // (index, new count)
  {
    std::vector<std::size_t> final_count(n_, 0);
    for (std::size_t j = 0; j < indices.size(); ++j) final_count[indices[j]] = readings[j];
    for (std::size_t i = 0; i < n_; ++i) {
      if (final_count[i] != 0 && final_count[i] != readings_[i]) {
        changes.emplace_back(i, final_count[i]);
      }
    }
  }
  const auto n = static_cast<Eigen::Index>(n_);
  std::vector<FactorRotation> done;
  if (!changes.empty()) {
    // In place: a pivot can only fail when K + sigma_n^2 / readings is not numerically positive
    // definite, and then the factor of the unchanged samples is computed afresh (refactorise),
    // which leaves the model as it was to rounding without copying the factor on every call.
    // Hand-written rather than Eigen's LLT::rankUpdate: that one works on a factor it owns and
    // does not give the rotations, which V must follow.
    Eigen::VectorXd x(n);
    const std::vector<std::size_t> readings_before = readings_;
    for (const auto& [index, count] : changes) {
      const double delta = noiseOf(count) - noiseOf(readings_[index]);
      FactorRotation r;
      r.first = index;
      r.sign = delta > 0.0 ? 1.0 : -1.0;
      const auto i0 = static_cast<Eigen::Index>(index);
      x.tail(n - i0).setZero();
      x[i0] = std::sqrt(std::abs(delta));
      r.c.reserve(static_cast<std::size_t>(n - i0));
      r.s.reserve(static_cast<std::size_t>(n - i0));
      for (Eigen::Index k = i0; k < n; ++k) {
        const double lkk = L_(k, k);
        const double r2 = lkk * lkk + r.sign * x[k] * x[k];
        if (!(r2 > 0.0) || !std::isfinite(r2)) {
          readings_ = readings_before;
          refactorise();
          throw std::runtime_error(
              "GaussianProcess: setReadings: the factor's pivot^2 = " + formatValue(r2) +
              " at sample " + std::to_string(k) + " after sample " + std::to_string(index) +
              "'s readings became " + std::to_string(count) +
              "; K + sigma_n^2 / readings is not numerically positive definite: " +
              conditioningHint());
        }
        const double rkk = std::sqrt(r2);
        const double c = rkk / lkk, sn = x[k] / lkk;
        L_(k, k) = rkk;
        const Eigen::Index below = n - k - 1;
        if (below > 0) {
          auto col = L_.col(k).segment(k + 1, below);
          auto xs = x.tail(below);
          col = (col + r.sign * sn * xs) / c;
          xs = c * xs - sn * col;
        }
        r.c.push_back(c);
        r.s.push_back(sn);
      }
      readings_[index] = count;
      done.push_back(std::move(r));
    }
  }
  for (std::size_t j = 0; j < indices.size(); ++j) y_[static_cast<Eigen::Index>(indices[j])] = y[j];
  // The factor (from the first change on) and the targets changed: re-solve both.
  zy_.head(n) = y_.head(n);
  z1_.head(n).setOnes();
  solveLower(zy_.head(n));
  solveLower(z1_.head(n));
  updatePriorMean();
  if (rotations != nullptr) {
    for (FactorRotation& r : done) rotations->push_back(std::move(r));
  }
}

void GaussianProcess::fit(const Eigen::Ref<const Eigen::MatrixXd>& X,
                          const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (X.cols() != input_dim_) {
    throw std::invalid_argument("GaussianProcess: fit: X has " + std::to_string(X.cols()) +
                                " columns, expected " + std::to_string(input_dim_));
  }
  if (X.rows() != y.size()) {
    throw std::invalid_argument("GaussianProcess: fit: X has " + std::to_string(X.rows()) +
                                " rows but y has " + std::to_string(y.size()) + " entries");
  }
  if (!X.allFinite()) throw std::invalid_argument("GaussianProcess: fit: X has a non-finite entry");
  if (!y.allFinite()) throw std::invalid_argument("GaussianProcess: fit: y has a non-finite entry");
  for (Eigen::Index i = 0; i < y.size(); ++i) checkTarget(y[i], "fit: y");
  const Eigen::Index k = X.rows();
  Eigen::MatrixXd K(k, k);
  kernelMatrix(X, X, K);
  K.diagonal().array() += params_.noise_variance;
  Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(K);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("GaussianProcess: fit: LLT of K + sigma_n^2 I failed (" +
                             std::to_string(k) +
                             " samples); not numerically positive definite: " + conditioningHint());
  }
  n_ = 0;
  reserve(static_cast<std::size_t>(k));
  n_ = static_cast<std::size_t>(k);
  readings_.assign(n_, 1);
  X_.topRows(k) = X;
  y_.head(k) = y;
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>() = llt.matrixL();
  zy_.head(k) = llt.matrixL().solve(y);
  z1_.head(k) = llt.matrixL().solve(Eigen::VectorXd::Ones(k));
  updatePriorMean();
}

std::size_t GaussianProcess::size() const { return n_; }

Prediction GaussianProcess::predict(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  checkInput(x, "predict: x");
  const auto k = static_cast<Eigen::Index>(n_);
  Eigen::VectorXd kx(k);
  kernelMatrix(X_.topRows(k), x.transpose(), kx);
  solveLower(kx);
  Prediction p;
  // eq. (12) with v = L^-1 k_x: m + k_x^T (K + sigma_n^2 I)^-1 (y - m 1) = m + v.(L^-1 y - m L^-1
  // 1).
  p.mean = prior_mean_ + kx.dot(zy_.head(k)) - prior_mean_ * kx.dot(z1_.head(k));
  // Rounding can push the latent variance of a query on top of dense data a hair below 0.
  p.variance = std::max(0.0, signal_var_ - kx.squaredNorm());
  return p;
}

void GaussianProcess::predict(const Eigen::Ref<const Eigen::MatrixXd>& Xq, Eigen::VectorXd& mean,
                              Eigen::VectorXd& variance) const {
  if (Xq.cols() != input_dim_) {
    throw std::invalid_argument("GaussianProcess: predict: Xq has " + std::to_string(Xq.cols()) +
                                " columns, expected " + std::to_string(input_dim_));
  }
  if (!Xq.allFinite()) {
    throw std::invalid_argument("GaussianProcess: predict: Xq has a non-finite entry");
  }
  const Eigen::Index m = Xq.rows();
  const auto k = static_cast<Eigen::Index>(n_);
  mean.resize(m);
  variance.resize(m);
  if (k == 0) {
    mean.setConstant(prior_mean_);
    variance.setConstant(signal_var_);
    return;
  }
  const Eigen::VectorXd z = zy_.head(k) - prior_mean_ * z1_.head(k);  // L^-1 (y - m 1)
  Eigen::MatrixXd Kq(k, std::min(m, kPredictBlock));
  for (Eigen::Index start = 0; start < m; start += kPredictBlock) {
    const Eigen::Index b = std::min(kPredictBlock, m - start);
    auto block = Kq.leftCols(b);
    kernelMatrix(X_.topRows(k), Xq.middleRows(start, b), block);
    L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(block);
    mean.segment(start, b).noalias() = block.transpose() * z;
    mean.segment(start, b).array() += prior_mean_;
    variance.segment(start, b) =
        (signal_var_ - block.colwise().squaredNorm().array()).max(0.0).transpose();
  }
}

Eigen::Ref<const Eigen::MatrixXd> GaussianProcess::inputs() const {
  return X_.topRows(static_cast<Eigen::Index>(n_));
}
Eigen::Ref<const Eigen::VectorXd> GaussianProcess::targets() const {
  return y_.head(static_cast<Eigen::Index>(n_));
}
Eigen::Ref<const Eigen::MatrixXd> GaussianProcess::choleskyLower() const {
  const auto k = static_cast<Eigen::Index>(n_);
  return L_.topLeftCorner(k, k);
}
Eigen::Ref<const Eigen::VectorXd> GaussianProcess::whitenedTargets() const {
  return zy_.head(static_cast<Eigen::Index>(n_));
}
Eigen::Ref<const Eigen::VectorXd> GaussianProcess::whitenedOnes() const {
  return z1_.head(static_cast<Eigen::Index>(n_));
}

}  // namespace haptic_exploration
