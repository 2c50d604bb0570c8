#include "haptic_exploration/learning/gaussian_process.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace haptic_exploration {
namespace {

constexpr double kTwoPiE = 2.0 * 3.14159265358979323846 * 2.71828182845904523536;
// Queries are processed in blocks so batch predict needs O(n * block) memory for any m.
constexpr Eigen::Index kPredictBlock = 512;

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

// Largest |target|: a finite target near the double range (1e308) overflows L^-1 y (y / pivot),
// the sum behind the prior mean and the sums of eq. (12) to Inf, and the predictions to NaN. At
// 1e150 every such sum, and the square of any of its terms, stays finite for any sample count
// that fits in memory; forces are tens of newtons.
constexpr double kMaxAbsTarget = 1e150;

void checkTarget(double y, const char* what) {
  if (!(std::abs(y) <= kMaxAbsTarget)) {
    std::ostringstream msg;
    msg << "GaussianProcess: " << what << " = " << y << " is beyond +-" << kMaxAbsTarget
        << " (the posterior would overflow)";
    throw std::invalid_argument(msg.str());
  }
}

// %g keeps tiny and huge values readable (std::to_string prints 1e-200 as 0.000000).
std::string formatValue(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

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
  const auto k = static_cast<Eigen::Index>(n_);
  prior_mean_ = k > 0 ? y_.head(k).mean() : 0.0;
}

Eigen::VectorXd GaussianProcess::weights() const {
  // alpha = L^-T (L^-1 y - m L^-1 1) = (K + sigma_n^2 I)^-1 (y - m 1). Nothing else needs it
  // (predict uses v = L^-1 k_x), so add and setTarget skip this second O(n^2) solve.
  const auto k = static_cast<Eigen::Index>(n_);
  Eigen::VectorXd alpha = zy_.head(k) - prior_mean_ * z1_.head(k);
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().transpose().solveInPlace(alpha);
  return alpha;
}

void GaussianProcess::add(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  checkInput(x, "add: x");
  if (!std::isfinite(y)) throw std::invalid_argument("GaussianProcess: add: y is not finite");
  checkTarget(y, "add: y");
  const auto k = static_cast<Eigen::Index>(n_);
  reserve(n_ + 1);
  // New factor row l = L^-1 k_x, pivot^2 = k(x,x) + sigma_n^2 - |l|^2 (>= sigma_n^2 in exact
  // arithmetic, so a near-duplicate input is fine; a failure means numerical trouble).
  Eigen::VectorXd l(k);
  kernelMatrix(X_.topRows(k), x.transpose(), l);
  if (k > 0) L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(l);
  const double pivot2 = signal_var_ + params_.noise_variance - l.squaredNorm();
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
  ++n_;
  updatePriorMean();
}

void GaussianProcess::removeLast() {
  if (n_ == 0) throw std::logic_error("GaussianProcess: removeLast on an empty model");
  --n_;
  updatePriorMean();
}

void GaussianProcess::setTarget(std::size_t i, double y) {
  if (i >= n_) {
    throw std::invalid_argument("GaussianProcess: setTarget: index " + std::to_string(i) +
                                " out of range (size " + std::to_string(n_) + ")");
  }
  if (!std::isfinite(y)) {
    throw std::invalid_argument("GaussianProcess: setTarget: y is not finite");
  }
  checkTarget(y, "setTarget: y");
  const auto k = static_cast<Eigen::Index>(n_);
  y_[static_cast<Eigen::Index>(i)] = y;
  zy_.head(k) = y_.head(k);
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(zy_.head(k));
  updatePriorMean();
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
  if (k > 0) L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(kx);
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
