#include "fwslam/preprocess/flapping_harmonics.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

// A fit needs this many samples beyond its unknowns to be trusted; with fewer
// (very short windows) the sample is left as measured.
constexpr int kMinSpareSamples = 2;

// Largest number of unknowns of one fit (the Check() bounds): fixed-size
// matrices keep the hundreds of small fits per frame off the heap.
constexpr int kMaxHarmonics = 10;
constexpr int kMaxTrendDegree = 3;
constexpr int kMaxUnknowns = kMaxTrendDegree + 1 + 2 * kMaxHarmonics;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxUnknowns, kMaxUnknowns>;
using Rhs = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxUnknowns, 3>;

struct LocalFit {
  double cost = std::numeric_limits<double>::infinity();  ///< Residual variance, rad^2.
  Vec3 harmonics_at_center = Vec3::Zero();                 ///< The fitted oscillation at the centre sample.
};

// Least-squares trend + harmonics of f over samples [lo, hi], time measured
// from `center`, through the normal equations.
// Frequency a sinusoid of f Hz shows when sampled at fps, in [0, fps / 2].
double AliasedHz(double f, double fps) { return std::abs(f - fps * std::round(f / fps)); }

// The harmonics of f a fit over `rows` samples can tell apart: sampled at
// fps, a harmonic aliases (2 x 10 Hz shows at 10 Hz at 30 fps, 3 x 8 Hz at
// 6 Hz) and is dropped when it lands within the fit's frequency resolution
// of the trend (0 Hz) or of a lower harmonic kept; fitting it would make the
// normal equations singular. Bit h-1 set = harmonic h kept.
unsigned SeparableHarmonics(double f, double fps, int rows, int harmonics) {
  const double resolution = fps / rows;
  unsigned kept = 0;
  for (int h = 1; h <= harmonics; ++h) {
    const double alias = AliasedHz(h * f, fps);
    bool separable = alias >= resolution;
    for (int j = 1; j < h && separable; ++j)
      if ((kept >> (j - 1)) & 1u) separable = std::abs(alias - AliasedHz(j * f, fps)) >= resolution;
    if (separable) kept |= 1u << (h - 1);
  }
  return kept;
}

LocalFit FitLocally(const std::vector<Vec3>& path, int lo, int hi, int center, double fps, double f,
                    const FlappingHarmonicsConfig& config) {
  const int rows = hi - lo + 1;
  const int trend_terms = config.trend_degree + 1;
  const unsigned kept = SeparableHarmonics(f, fps, rows, config.harmonics);
  int kept_count = 0;
  for (int h = 1; h <= config.harmonics; ++h) kept_count += (kept >> (h - 1)) & 1u;
  const int unknowns = trend_terms + 2 * kept_count;
  LocalFit fit;
  if (rows < unknowns + kMinSpareSamples) return fit;
  Normal normal = Normal::Zero(unknowns, unknowns);
  Rhs rhs = Rhs::Zero(unknowns, 3);
  double b_squared = 0.0;
  // sin/cos of the fundamental's phase advance by one sample by rotation, and
  // the harmonics follow by angle addition: no trigonometry per row.
  const double step = 2.0 * M_PI * f / fps;
  const double start = (lo - center) * step;
  const double cos_step = std::cos(step), sin_step = std::sin(step);
  double c1 = std::cos(start), s1 = std::sin(start);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxUnknowns, 1> a(unknowns);
  for (int r = 0; r < rows; ++r) {
    // The trend in flapping periods keeps the normal equations well scaled.
    const double u = (lo + r - center) * f / fps;
    double power = 1.0;
    for (int d = 0; d < trend_terms; ++d, power *= u) a[d] = power;
    double ch = c1, sh = s1;
    for (int h = 1, column = trend_terms; h <= config.harmonics; ++h) {
      if ((kept >> (h - 1)) & 1u) {
        a[column++] = sh;
        a[column++] = ch;
      }
      const double next_c = ch * c1 - sh * s1;
      sh = sh * c1 + ch * s1;
      ch = next_c;
    }
    const Vec3& b = path[lo + r];
    normal.selfadjointView<Eigen::Lower>().rankUpdate(a);
    rhs += a * b.transpose();
    b_squared += b.squaredNorm();
    const double next_c1 = c1 * cos_step - s1 * sin_step;
    s1 = s1 * cos_step + c1 * sin_step;
    c1 = next_c1;
  }
  const Eigen::LDLT<Normal, Eigen::Lower> solver(normal);
  if (solver.info() != Eigen::Success) return fit;
  const Rhs x = solver.solve(rhs);
  if (!x.allFinite()) return fit;
  // Residual variance (|b|^2 - x . A^T b over the degrees of freedom), so
  // fits that keep different harmonics compare fairly.
  fit.cost = (b_squared - x.cwiseProduct(rhs).sum()) / (rows - unknowns);
  // At the centre every sine is 0, every cosine 1.
  for (int i = 0; i < kept_count; ++i) fit.harmonics_at_center += x.row(trend_terms + 2 * i + 1).transpose();
  return fit;
}

}  // namespace

void FlappingHarmonicsConfig::Check() const {
  if (harmonics < 0 || harmonics > kMaxHarmonics)
    throw Error("FlappingHarmonicsConfig: harmonics must be in [0, " + std::to_string(kMaxHarmonics) + "]");
  if (trend_degree < 0 || trend_degree > kMaxTrendDegree)
    throw Error("FlappingHarmonicsConfig: trend_degree must be in [0, " + std::to_string(kMaxTrendDegree) + "]");
  if (!(periods >= 1.0)) throw Error("FlappingHarmonicsConfig: periods must be >= 1");
  if (!(frequency_search >= 0 && frequency_search < 0.5))
    throw Error("FlappingHarmonicsConfig: frequency_search must be in [0, 0.5)");
  if (frequency_steps < 3) throw Error("FlappingHarmonicsConfig: frequency_steps must be >= 3");
}

std::vector<Vec3> RemoveFlappingHarmonics(const std::vector<Vec3>& path, double fps, double flap_hz,
                                          const FlappingHarmonicsConfig& config) {
  if (!(fps > 0 && flap_hz > 0)) throw Error("RemoveFlappingHarmonics: fps and flap_hz must be positive");
  config.Check();
  const int n = static_cast<int>(path.size());
  const int half_span = static_cast<int>(std::ceil(config.periods * fps / flap_hz));
  std::vector<Vec3> out = path;
  if (config.harmonics == 0) return out;
  std::vector<double> grid(config.frequency_steps), cost(config.frequency_steps);
  for (int j = 0; j < config.frequency_steps; ++j)
    grid[j] = flap_hz * (1.0 + config.frequency_search * (2.0 * j / (config.frequency_steps - 1) - 1.0));
  for (int k = 0; k < n; ++k) {
    const int lo = std::max(0, k - half_span), hi = std::min(n - 1, k + half_span);
    int best = 0;
    for (int j = 0; j < config.frequency_steps; ++j) {
      cost[j] = FitLocally(path, lo, hi, k, fps, grid[j], config).cost;
      if (cost[j] < cost[best]) best = j;
    }
    if (!std::isfinite(cost[best])) continue;
    double f = grid[best];
    if (best > 0 && best + 1 < config.frequency_steps) {
      // Vertex of the parabola through the best grid point and its neighbours.
      const double curvature = cost[best - 1] - 2.0 * cost[best] + cost[best + 1];
      if (curvature > 0) f += 0.5 * (cost[best - 1] - cost[best + 1]) / curvature * (grid[1] - grid[0]);
    }
    const LocalFit fit = FitLocally(path, lo, hi, k, fps, f, config);
    if (std::isfinite(fit.cost)) out[k] -= fit.harmonics_at_center;
  }
  return out;
}

}  // namespace fwslam
