#pragma once
// Heat kernel signature (Sun, Ovsjanikov & Guibas 2009) and its scale-invariant version
// (Bronstein & Kokkinos 2010), from a truncated Laplace-Beltrami spectrum.
//
// HKS(x, t) = sum_i exp(-t lambda_i) phi_i(x)^2, over every eigenpair given, the constant
// one included: it contributes 1 / area, the limit of h as t grows, which makes the signal
// below flatten out at large t instead of falling without bound.
//
// SIHKS: scaling a shape by s maps lambda -> lambda / s^2 and h(x, t) -> s^-2 h(x, t / s^2).
// Sampling t = alpha^tau turns the time scaling into a shift of tau by 2 log_alpha s and the
// factor into an additive constant of log h; the derivative in tau removes the constant,
// the magnitude of the Fourier transform in tau removes the shift. The magnitude of a DFT is
// shift-invariant only if the window holds the whole signal, so the window must extend
// from where truncation has flattened h (t << 1 / lambda_max) to where only the constant
// is left (t >> 1 / lambda_1), with room for the shift.
#include <Eigen/Core>

namespace bsc {

struct Spectrum;  // spectrum.h

struct SihksOptions {
  double alpha = 2.0;     // t = alpha^tau
  double tau_step = 0.5;  // sampling step in tau; the signal is smooth in tau (its
                          // spectrum falls off like exp(-14 f) per cycle per unit), so
                          // 1/2 keeps aliasing below 1e-6 of the kept content
  double window = 32.0;   // length of the tau window (65 samples with the defaults)
  int frequencies = 16;   // |DFT| bins kept: 0 .. frequencies - 1
  // Where the window lies. Spectrum (default): centred between log_alpha(lower / lambda_max)
  // and log_alpha(upper / lambda_1), the range in which the truncated signal varies; a
  // rescaled copy of a shape gets the window shifted by the same amount, and a near-isometric
  // one (slightly different eigenvalues) a window off by a fraction of its margin, which the
  // |DFT| absorbs. Absolute: tau from tau_start (the classic fixed range; then the time
  // unit, and the range of shape sizes it covers, are the caller's choice).
  enum class Window { Spectrum, Absolute } placement = Window::Spectrum;
  double lower = 1e-2;     // t * lambda_max where the truncated signal has flattened
  double upper = 20.0;     // t * lambda_1 where only the constant is left
  double tau_start = 0.0;  // first tau for Window::Absolute
};

// n x times.size(): column j is HKS at times[j].
Eigen::MatrixXd heat_kernel_signature(const Spectrum& spectrum, const Eigen::VectorXd& times);

// The sampled times of the SIHKS window for this spectrum.
Eigen::VectorXd sihks_times(const Spectrum& spectrum, const SihksOptions& options = {});

// n x options.frequencies: row i is vertex i's scale-invariant descriptor.
Eigen::MatrixXd scale_invariant_hks(const Spectrum& spectrum, const SihksOptions& options = {});

}  // namespace bsc
