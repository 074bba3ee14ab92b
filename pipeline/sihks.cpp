#include "sihks.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "spectrum.h"

namespace bsc {
namespace {

void check_spectrum(const Spectrum& s) {
  if (s.values.size() == 0 || s.vectors.cols() != s.values.size())
    throw std::invalid_argument("heat kernel signature: empty or inconsistent spectrum");
}

}  // namespace

Eigen::MatrixXd heat_kernel_signature(const Spectrum& spectrum, const Eigen::VectorXd& times) {
  check_spectrum(spectrum);
  const Eigen::Index k = spectrum.values.size();
  // exp(-t lambda) per (eigenvalue, time); lambda clamped at 0 (the constant pair comes out
  // as +-1e-15 from the solver).
  Eigen::MatrixXd decay(k, times.size());
  for (Eigen::Index j = 0; j < times.size(); ++j)
    for (Eigen::Index i = 0; i < k; ++i)
      decay(i, j) = std::exp(-times[j] * std::max(spectrum.values[i], 0.0));
  const Eigen::MatrixXd squared = spectrum.vectors.array().square().matrix();
  // Terms with t (lambda_i - lambda_min) > 50 weigh under e^-50 = 2e-22 of the smallest
  // eigenvalue's term, far below double precision of the sum: at large t only the first
  // eigenpairs count. Consecutive times that need a similar number of eigenpairs (within a
  // factor 2) share one matrix product.
  const double lambda_min = std::max(spectrum.values.minCoeff(), 0.0);
  const Eigen::Index nt = times.size();
  std::vector<Eigen::Index> needed(nt, 0);
  for (Eigen::Index j = 0; j < nt; ++j)
    for (Eigen::Index i = 0; i < k; ++i)
      if (times[j] * (std::max(spectrum.values[i], 0.0) - lambda_min) <= 50.0) needed[j] = i + 1;
  Eigen::MatrixXd h(squared.rows(), nt);
  for (Eigen::Index j0 = 0; j0 < nt;) {
    Eigen::Index used = needed[j0], j1 = j0 + 1;
    while (j1 < nt && 2 * needed[j1] >= used) used = std::max(used, needed[j1++]);
    h.middleCols(j0, j1 - j0).noalias() =
        squared.leftCols(used) * decay.block(0, j0, used, j1 - j0);
    j0 = j1;
  }
  return h;
}

Eigen::VectorXd sihks_times(const Spectrum& spectrum, const SihksOptions& o) {
  check_spectrum(spectrum);
  if (!(o.alpha > 1) || !(o.tau_step > 0) || !(o.window >= 2 * o.tau_step) || o.frequencies < 1)
    throw std::invalid_argument(
        "scale_invariant_hks: need alpha > 1, tau_step > 0, window >= 2 steps, frequencies >= 1");
  const int samples = static_cast<int>(std::lround(o.window / o.tau_step)) + 1;
  double tau0 = o.tau_start;
  if (o.placement == SihksOptions::Window::Spectrum) {
    const double lambda_max = spectrum.values.maxCoeff();
    if (!(lambda_max > 0))
      throw std::invalid_argument("scale_invariant_hks: spectrum has no positive eigenvalue");
    // First non-zero eigenvalue: the constant pair(s) come out many orders below the rest.
    double lambda_1 = lambda_max;
    for (Eigen::Index i = 0; i < spectrum.values.size(); ++i)
      if (spectrum.values[i] > 1e-9 * lambda_max) lambda_1 = std::min(lambda_1, spectrum.values[i]);
    const double log_alpha = std::log(o.alpha);
    const double tau_lo = std::log(o.lower / lambda_max) / log_alpha;
    const double tau_hi = std::log(o.upper / lambda_1) / log_alpha;
    tau0 = 0.5 * (tau_lo + tau_hi) - 0.5 * (samples - 1) * o.tau_step;
  }
  Eigen::VectorXd times(samples);
  for (int j = 0; j < samples; ++j) times[j] = std::pow(o.alpha, tau0 + j * o.tau_step);
  return times;
}

Eigen::MatrixXd scale_invariant_hks(const Spectrum& spectrum, const SihksOptions& o) {
  const Eigen::VectorXd times = sihks_times(spectrum, o);
  Eigen::MatrixXd h = heat_kernel_signature(spectrum, times);
  const Eigen::Index n = h.rows(), samples = h.cols(), m = samples - 1;
  // log h (h > 0: the constant pair alone gives 1 / area), then differences in tau.
  h = h.array().max(std::numeric_limits<double>::min()).log().matrix();
  const Eigen::MatrixXd diff = h.rightCols(m) - h.leftCols(m);
  // |DFT| over the m differences: a Riemann sum of the Fourier transform of d log h / d tau,
  // independent of the step; bin k is k / window cycles per unit of tau.
  const int nf = static_cast<int>(std::min<Eigen::Index>(o.frequencies, m));
  Eigen::MatrixXd basis(m, 2 * nf);
  for (Eigen::Index j = 0; j < m; ++j)
    for (int f = 0; f < nf; ++f) {
      const double angle =
          -2.0 * std::numbers::pi * static_cast<double>(j * f) / static_cast<double>(m);
      basis(j, f) = std::cos(angle);
      basis(j, nf + f) = std::sin(angle);
    }
  const Eigen::MatrixXd spectrum_ri = diff * basis;
  Eigen::MatrixXd out(n, o.frequencies);
  out.setZero();
  out.leftCols(nf) =
      (spectrum_ri.leftCols(nf).array().square() + spectrum_ri.rightCols(nf).array().square())
          .sqrt()
          .matrix();
  return out;
}

}  // namespace bsc
