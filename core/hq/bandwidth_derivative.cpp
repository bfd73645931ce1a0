#include "core/hq/bandwidth_derivative.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>

#include "core/model/units.hpp"

namespace rotorhq::hq {

namespace {

using Complex = std::complex<double>;

// G, dG/d omega and dG/dX_k at one frequency.
struct PointDerivatives {
  Complex g, dg_domega;
  std::vector<Complex> dg;
  // Phase (deg) and gain (dB) derivatives.
  double DPhaseDomega() const { return (dg_domega / g).imag() * kRadToDeg; }
  double DPhase(std::size_t k) const { return (dg[k] / g).imag() * kRadToDeg; }
  double DGainDomega() const { return (dg_domega / g).real() * 20.0 / std::log(10.0); }
  double DGain(std::size_t k) const { return (dg[k] / g).real() * 20.0 / std::log(10.0); }
};

PointDerivatives At(const LinearModel& model, int input, int output,
                    const std::vector<LinearModel>& derivatives, double omega) {
  const Eigen::Index n = model.A.rows();
  const Eigen::MatrixXcd M =
      Complex(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - model.A.cast<Complex>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const Eigen::VectorXcd b = model.B.col(input).cast<Complex>();
  const Eigen::VectorXcd c = model.C.row(output).transpose().cast<Complex>();
  const Eigen::VectorXcd x = lu.solve(b);                // M^-1 b
  const Eigen::VectorXcd z = lu.transpose().solve(c);    // M^-T c, so z^T = c^T M^-1
  PointDerivatives p;
  p.g = z.transpose() * b;
  p.g += model.D(output, input);
  p.dg_domega = Complex(0.0, -1.0) * Complex(z.transpose() * x);
  for (const LinearModel& d : derivatives) {
    Complex dg = z.transpose() * (d.A.cast<Complex>() * x);
    dg += Complex(z.transpose() * d.B.col(input).cast<Complex>());
    dg += Complex(d.C.row(output).cast<Complex>() * x);
    dg += d.D(output, input);
    p.dg.push_back(dg);
  }
  return p;
}

// d omega_c of a phase crossing at omega_c (false when the phase only touches the level there).
bool PhaseCrossing(const PointDerivatives& p, std::vector<double>& out, std::string& why,
                   const char* name, double omega) {
  const double slope = p.DPhaseDomega();
  if (!(std::abs(slope) > 1e-9)) {
    why = fmt::format("the phase is stationary at {} ({:.6g} rad/s): its crossing has no "
                      "derivative",
                      name, omega);
    return false;
  }
  out.resize(p.dg.size());
  for (std::size_t k = 0; k < p.dg.size(); ++k) out[k] = -p.DPhase(k) / slope;
  return true;
}

}  // namespace

BandwidthDerivative DifferentiateBandwidth(const LinearModel& model, int input, int output,
                                           ResponseType type, const BandwidthResult& bw,
                                           const std::vector<LinearModel>& derivatives,
                                           const BandwidthOptions& options) {
  BandwidthDerivative out;
  const std::size_t nk = derivatives.size();
  out.d_omega_bw.assign(nk, 0.0);
  out.d_tau_p.assign(nk, 0.0);
  out.omega_bw_defined = bw.omega_bw_rad_s.has_value();
  out.tau_p_defined = bw.tau_p_s.has_value();

  std::vector<double> d180;
  if (bw.omega_180_rad_s) {
    const PointDerivatives p180 = At(model, input, output, derivatives, *bw.omega_180_rad_s);
    if (!PhaseCrossing(p180, d180, out.message, "omega_180", *bw.omega_180_rad_s)) return out;
    if (bw.tau_p_s) {
      // slope = (1/w180) sum a_i Phi(w180 c_i), a_i = (c_i - mean c) / sum (c - mean c)^2.
      const int m = options.tau_p_fit_points;
      const double w180 = *bw.omega_180_rad_s;
      std::vector<double> c(static_cast<std::size_t>(m));
      double mean = 0.0;
      for (int i = 0; i < m; ++i) mean += (c[static_cast<std::size_t>(i)] = 1.0 + double(i) / (m - 1));
      mean /= m;
      double sxx = 0.0;
      for (double ci : c) sxx += (ci - mean) * (ci - mean);
      std::vector<double> d_slope(nk, 0.0);
      const double slope = -2.0 * kRadToDeg * *bw.tau_p_s;  // deg per rad/s (TauP inverted)
      for (int i = 0; i < m; ++i) {
        const double ci = c[static_cast<std::size_t>(i)];
        const double a = (ci - mean) / sxx;
        const PointDerivatives p =
            i == 0 ? p180 : At(model, input, output, derivatives, w180 * ci);
        for (std::size_t k = 0; k < nk; ++k)
          d_slope[k] += a * (p.DPhase(k) + p.DPhaseDomega() * ci * d180[k]) / w180;
      }
      for (std::size_t k = 0; k < nk; ++k) {
        d_slope[k] -= slope * d180[k] / w180;
        out.d_tau_p[k] = -d_slope[k] / (2.0 * kRadToDeg);
      }
    }
  }
  if (!bw.omega_bw_rad_s) {
    out.ok = true;
    return out;
  }
  // omega_BW is omega_BW,phase, or for a rate type the gain crossing when that is lower.
  const bool by_gain = type == ResponseType::kRate && bw.omega_bw_gain_rad_s &&
                       *bw.omega_bw_rad_s == *bw.omega_bw_gain_rad_s &&
                       *bw.omega_bw_gain_rad_s < *bw.omega_bw_phase_rad_s;
  if (!by_gain) {
    const double w = *bw.omega_bw_phase_rad_s;
    if (!PhaseCrossing(At(model, input, output, derivatives, w), out.d_omega_bw, out.message,
                       "omega_BW,phase", w))
      return out;
  } else {
    const double wg = *bw.omega_bw_gain_rad_s;
    const PointDerivatives pg = At(model, input, output, derivatives, wg);
    const PointDerivatives p180 = At(model, input, output, derivatives, *bw.omega_180_rad_s);
    const double slope = pg.DGainDomega();
    if (!(std::abs(slope) > 1e-9)) {
      out.message = fmt::format(
          "the gain is stationary at omega_BW,gain ({:.6g} rad/s): its crossing has no derivative",
          wg);
      return out;
    }
    for (std::size_t k = 0; k < nk; ++k) {
      const double dh = pg.DGain(k) - p180.DGain(k) - p180.DGainDomega() * d180[k];
      out.d_omega_bw[k] = -dh / slope;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace rotorhq::hq
