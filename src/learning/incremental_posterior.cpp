#include "haptic_exploration/learning/incremental_posterior.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/x86_kernels.hpp"

namespace haptic_exploration {
namespace {
constexpr Eigen::Index kBlock = 512;     // queries per blocked triangular solve
constexpr std::size_t kRowBlock = 1024;  // rows per pass of the fused refresh (fits L1/L2)
constexpr std::size_t kWidth = detail::ColumnPanels::kWidth;
static_assert(kWidth == 16, "the panel kernels below are written for 16-float rows");

std::size_t panelsFor(std::size_t columns) { return (columns + kWidth - 1) / kWidth; }

// acc[q] += sum_j double(row_q[j]) * w[j] for `rows` consecutive 16-float rows of one panel.
// Every product and sum is in double: the floats convert exactly, so the only rounding beyond
// double's is the storage of V itself.
using PanelKernel = void (*)(const float* row, std::size_t rows, const double* w, double* acc);

void panelProductsPortable(const float* row, std::size_t rows, const double* w, double* acc) {
  for (std::size_t q = 0; q < rows; ++q, row += kWidth) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t j = 0; j < kWidth; j += 4) {
      for (std::size_t i = 0; i < 4; ++i) s[i] += static_cast<double>(row[j + i]) * w[j + i];
    }
    acc[q] += (s[0] + s[1]) + (s[2] + s[3]);
  }
}

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
// The same with AVX2 + FMA (chosen at run time: the library is built for baseline x86-64, where
// the float -> double conversions alone would make this pass compute-bound). Each group of four
// floats is converted straight from memory (no shuffles) and multiplied in double; one FMA chain
// per row, four rows at a time, so one horizontal reduction serves four sums.
__attribute__((target("avx2,fma"))) void panelProductsAvx2(const float* row, std::size_t rows,
                                                           const double* w, double* acc) {
  const __m256d w0 = _mm256_loadu_pd(w), w1 = _mm256_loadu_pd(w + 4);
  const __m256d w2 = _mm256_loadu_pd(w + 8), w3 = _mm256_loadu_pd(w + 12);
  std::size_t q = 0;
  for (; q + 4 <= rows; q += 4, row += 4 * kWidth) {
    __m256d sum[4];
    for (std::size_t i = 0; i < 4; ++i) {
      const float* r = row + i * kWidth;
      __m256d u = _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(r)), w0);
      u = _mm256_fmadd_pd(_mm256_cvtps_pd(_mm_loadu_ps(r + 4)), w1, u);
      u = _mm256_fmadd_pd(_mm256_cvtps_pd(_mm_loadu_ps(r + 8)), w2, u);
      sum[i] = _mm256_fmadd_pd(_mm256_cvtps_pd(_mm_loadu_ps(r + 12)), w3, u);
    }
    const __m256d h01 = _mm256_hadd_pd(sum[0], sum[1]);  // [a01 b01 a23 b23]
    const __m256d h23 = _mm256_hadd_pd(sum[2], sum[3]);  // [c01 d01 c23 d23]
    const __m256d sums = _mm256_add_pd(_mm256_permute2f128_pd(h01, h23, 0x20),
                                       _mm256_permute2f128_pd(h01, h23, 0x31));
    _mm256_storeu_pd(acc + q, _mm256_add_pd(_mm256_loadu_pd(acc + q), sums));
  }
  if (q < rows) panelProductsPortable(row, rows - q, w, acc + q);
}
#endif

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
// acc[q] += sum_g sum_j row_g,q[j] * w[16 g + j] over G panels (panels[g]: `rows` consecutive
// 16-float rows), for the new factor row's weights (|w| <= sigma_exp). In double the pass above
// is bound by the float -> double conversions (four per row, at most one per cycle), not by
// the bytes it reads. Here the weights are rounded to float and the products of G panels are
// summed in float, eight lanes per row, before one conversion per row; the rows' sums are
// added in double. The rounding this adds is bounded by a few float ulps of sum |w_j v_qj| <=
// |w| |v_q| <= sigma_exp^2, the order of V's own storage error (incremental_posterior.hpp).
template <std::size_t G>
__attribute__((target("avx2,fma"))) void panelGroupFloatAvx2(const float* const* panels,
                                                             std::size_t rows, const double* w,
                                                             double* acc) {
  __m256 lo[G], hi[G];
  for (std::size_t g = 0; g < G; ++g) {
    const double* wg = w + g * kWidth;
    lo[g] = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_loadu_pd(wg + 4)),
                            _mm256_cvtpd_ps(_mm256_loadu_pd(wg)));
    hi[g] = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_loadu_pd(wg + 12)),
                            _mm256_cvtpd_ps(_mm256_loadu_pd(wg + 8)));
  }
  std::size_t q = 0;
  for (; q + 4 <= rows; q += 4) {
    __m256 s[4];
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t off = (q + i) * kWidth;
      __m256 u = _mm256_mul_ps(_mm256_load_ps(panels[0] + off), lo[0]);
      u = _mm256_fmadd_ps(_mm256_load_ps(panels[0] + off + 8), hi[0], u);
      for (std::size_t g = 1; g < G; ++g) {
        u = _mm256_fmadd_ps(_mm256_load_ps(panels[g] + off), lo[g], u);
        u = _mm256_fmadd_ps(_mm256_load_ps(panels[g] + off + 8), hi[g], u);
      }
      s[i] = u;
    }
    // Each 128-bit half of h holds the four rows' sums over four of the eight lanes.
    const __m256 h = _mm256_hadd_ps(_mm256_hadd_ps(s[0], s[1]), _mm256_hadd_ps(s[2], s[3]));
    const __m256d sums = _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(h)),
                                       _mm256_cvtps_pd(_mm256_extractf128_ps(h, 1)));
    _mm256_storeu_pd(acc + q, _mm256_add_pd(_mm256_loadu_pd(acc + q), sums));
  }
  for (; q < rows; ++q) {
    double sum = 0.0;
    for (std::size_t g = 0; g < G; ++g) {
      for (std::size_t j = 0; j < kWidth; ++j) {
        sum += static_cast<double>(panels[g][q * kWidth + j]) * w[g * kWidth + j];
      }
    }
    acc[q] += sum;
  }
}

// The pass of a new factor row over `count` panels, four at a time.
__attribute__((target("avx2,fma"))) void factorRowProductsAvx2(const float* const* panels,
                                                               std::size_t count, std::size_t rows,
                                                               const double* w, double* acc) {
  std::size_t g = 0;
  for (; g + 4 <= count; g += 4) panelGroupFloatAvx2<4>(panels + g, rows, w + g * kWidth, acc);
  const double* const rest = w + g * kWidth;
  switch (count - g) {
    case 3:
      panelGroupFloatAvx2<3>(panels + g, rows, rest, acc);
      break;
    case 2:
      panelGroupFloatAvx2<2>(panels + g, rows, rest, acc);
      break;
    case 1:
      panelGroupFloatAvx2<1>(panels + g, rows, rest, acc);
      break;
    default:
      break;
  }
}
#endif

// acc[q * 4 * groups + j] += sum_i double(row_q[i]) * w[j * 16 + i] for `rows` rows of one
// panel and 4 * groups weight vectors (a rank-k refresh): each row is converted once and
// multiplied by every weight vector while it is in registers.
using MultiPanelKernel = void (*)(const float* row, std::size_t rows, const double* w,
                                  std::size_t groups, double* acc);

void multiPanelProductsPortable(const float* row, std::size_t rows, const double* w,
                                std::size_t groups, double* acc) {
  const std::size_t k = 4 * groups;
  for (std::size_t q = 0; q < rows; ++q, row += kWidth, acc += k) {
    for (std::size_t j = 0; j < k; ++j) {
      double s[4] = {0.0, 0.0, 0.0, 0.0};
      for (std::size_t i = 0; i < kWidth; i += 4) {
        for (std::size_t t = 0; t < 4; ++t) {
          s[t] += static_cast<double>(row[i + t]) * w[j * kWidth + i + t];
        }
      }
      acc[j] += (s[0] + s[1]) + (s[2] + s[3]);
    }
  }
}

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
__attribute__((target("avx2,fma"))) void multiPanelProductsAvx2(const float* row, std::size_t rows,
                                                                const double* w, std::size_t groups,
                                                                double* acc) {
  const std::size_t k = 4 * groups;
  for (std::size_t q = 0; q < rows; ++q, row += kWidth, acc += k) {
    const __m256d r0 = _mm256_cvtps_pd(_mm_loadu_ps(row));
    const __m256d r1 = _mm256_cvtps_pd(_mm_loadu_ps(row + 4));
    const __m256d r2 = _mm256_cvtps_pd(_mm_loadu_ps(row + 8));
    const __m256d r3 = _mm256_cvtps_pd(_mm_loadu_ps(row + 12));
    for (std::size_t g = 0; g < groups; ++g) {
      __m256d sum[4];
      for (std::size_t t = 0; t < 4; ++t) {
        const double* wj = w + (4 * g + t) * kWidth;
        __m256d u = _mm256_mul_pd(r0, _mm256_loadu_pd(wj));
        u = _mm256_fmadd_pd(r1, _mm256_loadu_pd(wj + 4), u);
        u = _mm256_fmadd_pd(r2, _mm256_loadu_pd(wj + 8), u);
        sum[t] = _mm256_fmadd_pd(r3, _mm256_loadu_pd(wj + 12), u);
      }
      const __m256d h01 = _mm256_hadd_pd(sum[0], sum[1]);
      const __m256d h23 = _mm256_hadd_pd(sum[2], sum[3]);
      const __m256d sums = _mm256_add_pd(_mm256_permute2f128_pd(h01, h23, 0x20),
                                         _mm256_permute2f128_pd(h01, h23, 0x31));
      double* out = acc + 4 * g;
      _mm256_storeu_pd(out, _mm256_add_pd(_mm256_loadu_pd(out), sums));
    }
  }
}
#endif

// One rank-one modification of the factor applied to the rows of one panel (GaussianProcess::
// FactorRotation), for all 16 columns: with per-column coefficients a = 1 / c, b = sign s / c,
// v' = a v + b t, t' = c t - s v', and lost += v^2 - v'^2 (the change of |v_q|^2). Columns
// the rotation does not reach carry a = 1, b = 0, c = 1, s = 0 and stay exactly as they are.
// The two mean terms follow in the same pass: dy += v' wy - v uy and d1 += v' w1 - v u1 (the
// weights are 0 outside the rotation's columns). t, lost, dy and d1: one entry per row.
struct PanelRotation {
  const double* a;
  const double* b;
  const double* c;
  const double* s;
  const double* uy;
  const double* u1;
  const double* wy;
  const double* w1;
};
struct RowSums {
  double* t;
  double* lost;
  double* dy;
  double* d1;
};
using RotationKernel = void (*)(float* panel, std::size_t rows, const PanelRotation& r,
                                const RowSums& sums);

void rotatePanelPortable(float* panel, std::size_t rows, const PanelRotation& r,
                         const RowSums& sums) {
  for (std::size_t q = 0; q < rows; ++q) {
    float* const row = panel + q * kWidth;
    double tq = sums.t[q], lq = 0.0, dy = 0.0, d1 = 0.0;
    for (std::size_t j = 0; j < kWidth; ++j) {
      const double v = row[j];
      const double nv = r.a[j] * v + r.b[j] * tq;
      tq = r.c[j] * tq - r.s[j] * nv;
      row[j] = static_cast<float>(nv);
      lq += v * v - nv * nv;
      dy += nv * r.wy[j] - v * r.uy[j];
      d1 += nv * r.w1[j] - v * r.u1[j];
    }
    sums.t[q] = tq;
    sums.lost[q] += lq;
    sums.dy[q] += dy;
    sums.d1[q] += d1;
  }
}

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
// The same four rows at a time: each 4 x 4 block of floats is transposed so that one vector
// holds one column of the four rows, whose recurrences then run side by side in double.
__attribute__((target("avx2,fma"))) void rotatePanelAvx2(float* panel, std::size_t rows,
                                                         const PanelRotation& r,
                                                         const RowSums& sums) {
  std::size_t q = 0;
  for (; q + 4 <= rows; q += 4) {
    float* const row = panel + q * kWidth;
    __m256d tq = _mm256_loadu_pd(sums.t + q);
    __m256d lq = _mm256_setzero_pd(), dy = _mm256_setzero_pd(), d1 = _mm256_setzero_pd();
    for (std::size_t k = 0; k < kWidth; k += 4) {
      __m128 c0 = _mm_loadu_ps(row + k), c1 = _mm_loadu_ps(row + kWidth + k);
      __m128 c2 = _mm_loadu_ps(row + 2 * kWidth + k), c3 = _mm_loadu_ps(row + 3 * kWidth + k);
      _MM_TRANSPOSE4_PS(c0, c1, c2, c3);
      __m128* const cols[4] = {&c0, &c1, &c2, &c3};
      for (std::size_t j = 0; j < 4; ++j) {
        const std::size_t col = k + j;
        const __m256d v = _mm256_cvtps_pd(*cols[j]);
        const __m256d nv = _mm256_fmadd_pd(_mm256_broadcast_sd(r.a + col), v,
                                           _mm256_mul_pd(_mm256_broadcast_sd(r.b + col), tq));
        tq = _mm256_fnmadd_pd(_mm256_broadcast_sd(r.s + col), nv,
                              _mm256_mul_pd(_mm256_broadcast_sd(r.c + col), tq));
        lq = _mm256_add_pd(lq, _mm256_fnmadd_pd(nv, nv, _mm256_mul_pd(v, v)));
        dy = _mm256_fmadd_pd(nv, _mm256_broadcast_sd(r.wy + col),
                             _mm256_fnmadd_pd(v, _mm256_broadcast_sd(r.uy + col), dy));
        d1 = _mm256_fmadd_pd(nv, _mm256_broadcast_sd(r.w1 + col),
                             _mm256_fnmadd_pd(v, _mm256_broadcast_sd(r.u1 + col), d1));
        *cols[j] = _mm256_cvtpd_ps(nv);
      }
      _MM_TRANSPOSE4_PS(c0, c1, c2, c3);
      _mm_storeu_ps(row + k, c0);
      _mm_storeu_ps(row + kWidth + k, c1);
      _mm_storeu_ps(row + 2 * kWidth + k, c2);
      _mm_storeu_ps(row + 3 * kWidth + k, c3);
    }
    _mm256_storeu_pd(sums.t + q, tq);
    _mm256_storeu_pd(sums.lost + q, _mm256_add_pd(_mm256_loadu_pd(sums.lost + q), lq));
    _mm256_storeu_pd(sums.dy + q, _mm256_add_pd(_mm256_loadu_pd(sums.dy + q), dy));
    _mm256_storeu_pd(sums.d1 + q, _mm256_add_pd(_mm256_loadu_pd(sums.d1 + q), d1));
  }
  if (q < rows) {
    rotatePanelPortable(panel + q * kWidth, rows - q, r,
                        RowSums{sums.t + q, sums.lost + q, sums.dy + q, sums.d1 + q});
  }
}
#endif

// The kernels the refreshes call: AVX2 + FMA where the CPU has them, chosen once at load.
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
const bool kAvx2 = detail::cpuHasAvx2Fma();
const MultiPanelKernel kMultiPanelProducts =
    kAvx2 ? multiPanelProductsAvx2 : multiPanelProductsPortable;
const PanelKernel kPanelProducts = kAvx2 ? panelProductsAvx2 : panelProductsPortable;
const RotationKernel kRotatePanel = kAvx2 ? rotatePanelAvx2 : rotatePanelPortable;
#else
const MultiPanelKernel kMultiPanelProducts = multiPanelProductsPortable;
const PanelKernel kPanelProducts = panelProductsPortable;
const RotationKernel kRotatePanel = rotatePanelPortable;
#endif
}  // namespace

IncrementalPosterior::IncrementalPosterior(int input_dim, GaussianProcessParams params)
    : gp_(input_dim, params) {
  Q_.resize(0, input_dim);
}

void IncrementalPosterior::reserve(std::size_t queries, std::size_t samples) {
  gp_.reserve(samples);
  growRows(queries);
  growCols(samples);
}

void IncrementalPosterior::growRows(std::size_t rows) {
  const std::size_t cap = V_.rowCapacity();
  if (rows <= cap) return;
  const std::size_t c = std::max<std::size_t>({rows, 2 * cap, 64});
  V_.reserve(c, V_.columnCapacity());
  const auto ci = static_cast<Eigen::Index>(c);
  Q_.conservativeResize(ci, Eigen::NoChange);
  var_.conservativeResize(ci);
  ay_.conservativeResize(ci);
  a1_.conservativeResize(ci);
  last_column_.conservativeResize(ci);
}

void IncrementalPosterior::growCols(std::size_t cols) {
  V_.reserve(V_.rowCapacity(), cols);  // adds whole panels; existing columns never move
}

void IncrementalPosterior::accumulateProducts(const std::vector<double>& weights,
                                              std::size_t first_panel, std::size_t first_row,
                                              std::size_t rows, double* acc) const {
  assert(weights.size() % kWidth == 0 && weights.size() / kWidth <= V_.panelCount());
  for (std::size_t p = first_panel; p < weights.size() / kWidth; ++p) {
    kPanelProducts(V_.panel(p) + first_row * kWidth, rows, weights.data() + p * kWidth, acc);
  }
}

void IncrementalPosterior::accumulateFactorRowProducts(const std::vector<double>& l,
                                                       std::size_t first_row, std::size_t rows,
                                                       double* acc) const {
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  if (kAvx2) {
    assert(l.size() % kWidth == 0 && l.size() / kWidth <= V_.panelCount());
    const std::size_t count = l.size() / kWidth;
    std::vector<const float*> panels(count);
    for (std::size_t p = 0; p < count; ++p) panels[p] = V_.panel(p) + first_row * kWidth;
    factorRowProductsAvx2(panels.data(), count, rows, l.data(), acc);
    return;
  }
#endif
  accumulateProducts(l, 0, first_row, rows, acc);
}

void IncrementalPosterior::addProducts(const std::vector<double>& weights, std::size_t first_panel,
                                       Eigen::VectorXd& terms) const {
  const std::size_t S = used_.size();
  double acc[kRowBlock];
  for (std::size_t start = 0; start < S; start += kRowBlock) {
    const std::size_t b = std::min(kRowBlock, S - start);
    std::fill(acc, acc + b, 0.0);
    accumulateProducts(weights, first_panel, start, b, acc);
    for (std::size_t q = 0; q < b; ++q) terms[static_cast<Eigen::Index>(start + q)] += acc[q];
  }
}

void IncrementalPosterior::addSample(const Eigen::Ref<const Eigen::VectorXd>& x, double y) {
  addSample(x, y, 1);
}

void IncrementalPosterior::addSample(const Eigen::Ref<const Eigen::VectorXd>& x, double y,
                                     std::size_t readings) {
  growCols(gp_.size() + 1);   // before the GP changes, so a bad_alloc leaves both consistent
  gp_.add(x, y, readings);    // throws (unchanged) on bad input or a failed pivot
  last_column_valid_ = true;  // every slot's exact new entry is kept below (or by computeSlot)
  const std::size_t n = gp_.size();
  const std::size_t S = used_.size();
  if (S == 0) return;
  const auto L = gp_.choleskyLower();
  const auto last = static_cast<Eigen::Index>(n - 1);
  const double inv_pivot = 1.0 / L(last, last);
  const double zy = gp_.whitenedTargets()[last];
  const double z1 = gp_.whitenedOnes()[last];
  // The new factor row l, zero-padded to whole panels (V's unused columns are finite, so the
  // zero weights cancel them).
  std::vector<double> l(panelsFor(n) * kWidth, 0.0);
  for (Eigen::Index j = 0; j < last; ++j) l[static_cast<std::size_t>(j)] = L(last, j);
  // One fused pass per block of rows: the kernel column, l.v_q, the new entry of every v_q,
  // and the variance and mean terms, while the block is in cache.
  Eigen::VectorXd k(static_cast<Eigen::Index>(std::min(kRowBlock, S)));
  double acc[kRowBlock];
  float* const new_column = V_.panel((n - 1) / kWidth) + (n - 1) % kWidth;  // row q: [q * 16]
  for (std::size_t start = 0; start < S; start += kRowBlock) {
    const std::size_t b = std::min(kRowBlock, S - start);
    auto kb = k.head(static_cast<Eigen::Index>(b));
    gp_.kernelMatrix(Q_.middleRows(static_cast<Eigen::Index>(start), static_cast<Eigen::Index>(b)),
                     x.transpose(), kb);
    std::fill(acc, acc + b, 0.0);
    accumulateFactorRowProducts(l, start, b, acc);
    for (std::size_t q = 0; q < b; ++q) {
      const std::size_t slot = start + q;
      const auto s = static_cast<Eigen::Index>(slot);
      const double c = (kb[static_cast<Eigen::Index>(q)] - acc[q]) * inv_pivot;
      new_column[slot * kWidth] = static_cast<float>(c);
      last_column_[s] = c;
      var_[s] -= c * c;
      ay_[s] += zy * c;
      a1_[s] += z1 * c;
    }
  }
}

void IncrementalPosterior::addSamples(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                      const Eigen::Ref<const Eigen::VectorXd>& y) {
  addSamples(X, y, std::vector<std::size_t>(static_cast<std::size_t>(X.rows()), 1));
}

void IncrementalPosterior::addSamples(const Eigen::Ref<const Eigen::MatrixXd>& X,
                                      const Eigen::Ref<const Eigen::VectorXd>& y,
                                      const std::vector<std::size_t>& readings) {
  const std::size_t n0 = gp_.size();
  const auto kb = static_cast<std::size_t>(X.rows());
  growCols(n0 + kb);             // before the GP changes, so a bad_alloc leaves both consistent
  gp_.addBatch(X, y, readings);  // throws (unchanged) on bad input or a failed factorisation
  if (kb == 0) return;
  last_column_valid_ = true;
  const std::size_t S = used_.size();
  if (S == 0) return;
  const auto L = gp_.choleskyLower();
  const auto e0 = static_cast<Eigen::Index>(n0);
  const auto ek = static_cast<Eigen::Index>(kb);
  // The new factor rows [B^T S]: B^T as zero-padded weights over V's old columns, S (k x k
  // lower) solves the new entries of every v_q from each other.
  const std::size_t old_panels = panelsFor(n0);
  const std::size_t groups = (kb + 3) / 4;
  const std::size_t kp = 4 * groups;  // weight vectors padded to whole groups of four
  // w[(p * kp + j) * 16 + i] = L(n0 + j, 16 p + i): each panel's weights side by side.
  std::vector<double> w(old_panels * kp * kWidth, 0.0);
  for (std::size_t j = 0; j < kb; ++j) {
    for (std::size_t i = 0; i < n0; ++i) {
      w[((i / kWidth) * kp + j) * kWidth + i % kWidth] =
          L(e0 + static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i));
    }
  }
  const Eigen::MatrixXd Sf = L.block(e0, e0, ek, ek);
  // Copies: a segment of the temporary Ref these accessors return would outlive it.
  const Eigen::VectorXd zy = gp_.whitenedTargets().segment(e0, ek);
  const Eigen::VectorXd z1 = gp_.whitenedOnes().segment(e0, ek);
  // Rows in blocks small enough that a block's slice of one panel (rows x 64 bytes) and its
  // products stay in L1/L2 while the panels pass: V is read from memory once.
  constexpr std::size_t kBurstRows = 256;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Eigen::MatrixXd K(static_cast<Eigen::Index>(std::min(kBurstRows, S)), ek);
  RowMajor acc(K.rows(), static_cast<Eigen::Index>(kp));
  for (std::size_t start = 0; start < S; start += kBurstRows) {
    const std::size_t b = std::min(kBurstRows, S - start);
    const auto eb = static_cast<Eigen::Index>(b);
    auto Kb = K.topRows(eb);
    gp_.kernelMatrix(Q_.middleRows(static_cast<Eigen::Index>(start), eb), X, Kb);
    acc.setZero();
    for (std::size_t p = 0; p < old_panels; ++p) {
      kMultiPanelProducts(V_.panel(p) + start * kWidth, b, w.data() + p * kp * kWidth, groups,
                          acc.data());
    }
    // Row q becomes (k_q - B^T v_q) S^-T: the k new entries of v_q.
    Eigen::MatrixXd C = Kb - acc.topLeftCorner(eb, ek);
    Sf.transpose().triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(C);
    for (std::size_t j = 0; j < kb; ++j) {
      const std::size_t col = n0 + j;
      float* const out = V_.panel(col / kWidth) + col % kWidth;
      const auto c = C.col(static_cast<Eigen::Index>(j));
      for (std::size_t q = 0; q < b; ++q) {
        out[(start + q) * kWidth] = static_cast<float>(c[static_cast<Eigen::Index>(q)]);
      }
    }
    const auto seg = [&](Eigen::VectorXd& v) {
      return v.segment(static_cast<Eigen::Index>(start), eb);
    };
    seg(last_column_) = C.col(ek - 1);
    seg(var_) -= C.rowwise().squaredNorm();
    seg(ay_) += C * zy;
    seg(a1_) += C * z1;
  }
}

void IncrementalPosterior::setTarget(std::size_t i, double y) { setTargets({i}, {y}); }

void IncrementalPosterior::setTargets(const std::vector<std::size_t>& indices,
                                      const std::vector<double>& y) {
  const Eigen::VectorXd zy_old = gp_.whitenedTargets();
  gp_.setTargets(indices, y);
  const std::size_t n = gp_.size();
  const std::size_t S = used_.size();
  if (S == 0 || indices.empty()) return;
  const std::size_t i = *std::min_element(indices.begin(), indices.end());
  // L^-1 e_i is zero above row i, so only columns i..n-1 of V see a change of L^-1 y.
  std::vector<double> dz(panelsFor(n) * kWidth, 0.0);
  const auto zy = gp_.whitenedTargets();
  for (std::size_t j = i; j < n; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    dz[j] = zy[e] - zy_old[e];
  }
  addProducts(dz, i / kWidth, ay_);
}

void IncrementalPosterior::setReadings(const std::vector<std::size_t>& indices,
                                       const std::vector<std::size_t>& readings,
                                       const std::vector<double>& y) {
  const Eigen::VectorXd zy_old = gp_.whitenedTargets(), z1_old = gp_.whitenedOnes();
  std::vector<GaussianProcess::FactorRotation> rotations;
  gp_.setReadings(indices, readings, y, &rotations);  // throws (unchanged)
  const std::size_t n = gp_.size();
  const std::size_t S = used_.size();
  if (S == 0 || indices.empty()) return;
  last_column_valid_ = false;
  const std::size_t panels = panelsFor(n);
  const auto zy_new = gp_.whitenedTargets();
  const auto z1_new = gp_.whitenedOnes();
  // L^-1 y and L^-1 1 change from the first changed sample on. Before the first rotation's
  // columns, V stays: the mean terms there change by v . (new - old), as in setTargets.
  const std::size_t first_target = *std::min_element(indices.begin(), indices.end());
  const std::size_t first_rotation = rotations.empty() ? n : rotations.front().first;
  if (first_target < first_rotation) {
    std::vector<double> dy(panels * kWidth, 0.0), d1(panels * kWidth, 0.0);
    for (std::size_t j = first_target; j < first_rotation; ++j) {
      const auto e = static_cast<Eigen::Index>(j);
      dy[j] = zy_new[e] - zy_old[e];
      d1[j] = z1_new[e] - z1_old[e];
    }
    addProducts(dy, first_target / kWidth, ay_);
    addProducts(d1, first_target / kWidth, a1_);
  }
  // Each rotation set moves V's rows like the factor's (GaussianProcess::FactorRotation), a
  // panel at a time (its rows stay in L2 across its 16 columns), four rows side by side;
  // |v_q|^2 and the mean terms follow in the same pass. The first rotation takes the old
  // L^-1 y off its columns' old values, and every rotation adds the new one on its new values
  // and takes it off its old ones: the sum is v_final . new - v_0 . old on those columns.
  std::vector<double> state(S), lost(S, 0.0), dsum_y(S, 0.0), dsum_1(S, 0.0);
  std::vector<double> a, b, c, sn, uy, u1, wy, w1;
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    const GaussianProcess::FactorRotation& r = rotations[k];
    // Coefficients over whole panels; columns outside [first, n) keep their values.
    a.assign(panels * kWidth, 1.0);
    b.assign(panels * kWidth, 0.0);
    c.assign(panels * kWidth, 1.0);
    sn.assign(panels * kWidth, 0.0);
    for (std::vector<double>* w : {&uy, &u1, &wy, &w1}) w->assign(panels * kWidth, 0.0);
    for (std::size_t j = 0; j < r.c.size(); ++j) {
      const std::size_t col = r.first + j;
      const auto e = static_cast<Eigen::Index>(col);
      a[col] = 1.0 / r.c[j];
      b[col] = r.sign * r.s[j] / r.c[j];
      c[col] = r.c[j];
      sn[col] = r.s[j];
      uy[col] = k == 0 ? zy_old[e] : zy_new[e];
      u1[col] = k == 0 ? z1_old[e] : z1_new[e];
      wy[col] = zy_new[e];
      w1[col] = z1_new[e];
    }
    std::fill(state.begin(), state.end(), 0.0);
    const RowSums sums{state.data(), lost.data(), dsum_y.data(), dsum_1.data()};
    for (std::size_t p = r.first / kWidth; p < panels; ++p) {
      const std::size_t o = p * kWidth;
      kRotatePanel(V_.panel(p), S,
                   PanelRotation{&a[o], &b[o], &c[o], &sn[o], &uy[o], &u1[o], &wy[o], &w1[o]},
                   sums);
    }
  }
  for (std::size_t q = 0; q < S; ++q) {
    const auto e = static_cast<Eigen::Index>(q);
    var_[e] += lost[q];
    ay_[e] += dsum_y[q];
    a1_[e] += dsum_1[q];
  }
}

void IncrementalPosterior::removeLastSample() {
  const std::size_t n = gp_.size();
  if (n == 0) throw std::logic_error("IncrementalPosterior: removeLastSample with no samples");
  const std::size_t S = used_.size();
  const double zy = gp_.whitenedTargets()[static_cast<Eigen::Index>(n - 1)];
  const double z1 = gp_.whitenedOnes()[static_cast<Eigen::Index>(n - 1)];
  for (std::size_t slot = 0; slot < S; ++slot) {
    const auto s = static_cast<Eigen::Index>(slot);
    // The double entry the refresh subtracted, if kept, so an add + remove round trip is exact.
    const double c = last_column_valid_ ? last_column_[s] : static_cast<double>(V_(slot, n - 1));
    var_[s] += c * c;
    ay_[s] -= zy * c;
    a1_[s] -= z1 * c;
  }
  gp_.removeLast();
  last_column_valid_ = false;
}

void IncrementalPosterior::computeSlot(std::size_t slot) {
  const auto s = static_cast<Eigen::Index>(slot);
  const auto n = static_cast<Eigen::Index>(gp_.size());
  const Eigen::VectorXd xq = Q_.row(s).transpose();
  Eigen::VectorXd v(n);
  gp_.kernelMatrix(gp_.inputs(), xq.transpose(), v);
  gp_.solveLower(v);
  for (Eigen::Index j = 0; j < n; ++j)
    V_(slot, static_cast<std::size_t>(j)) = static_cast<float>(v[j]);
  if (n > 0) last_column_[s] = v[n - 1];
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
    throw std::invalid_argument("IncrementalPosterior: removeQuery: slot " + std::to_string(slot) +
                                " is not in use");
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
    for (Eigen::Index q = 0; q < b; ++q) {
      const auto slot = static_cast<std::size_t>(start + q);
      for (Eigen::Index j = 0; j < n; ++j) {
        V_(slot, static_cast<std::size_t>(j)) = static_cast<float>(K(j, q));
      }
    }
    last_column_.segment(start, b) = K.row(n - 1).transpose();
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

void IncrementalPosterior::predictions(Eigen::VectorXd& mean, Eigen::VectorXd& variance) const {
  const auto S = static_cast<Eigen::Index>(used_.size());
  const double m = gp_.priorMean();
  mean = (m + ay_.head(S).array() - m * a1_.head(S).array()).matrix();
  variance = var_.head(S).cwiseMax(0.0);
}

Prediction IncrementalPosterior::prediction(std::size_t slot) const {
  return Prediction{mean(slot), variance(slot)};
}

}  // namespace haptic_exploration
