#include "core/model/tail_rotor.hpp"

#include <cmath>

namespace rotorhq {
namespace {

constexpr double kEps2 = 1e-6;

// F(li) = 2 li s(li + lc) - (ct0 - a_half li / 2), s(x) = sqrt(x^2 + eps^2) ~ |x|, and dF/dli.
template <class S>
void InflowResidual(const S& li, const S& lambda_c, const S& ct0, double a_half, S& f, S& df) {
  using std::sqrt;
  const S x = li + lambda_c;
  const S s = sqrt(x * x + kEps2);
  f = 2.0 * li * s - (ct0 - a_half * li / 2.0);
  df = 2.0 * s + 2.0 * li * x / s + a_half / 2.0;
}

}  // namespace

template <class S>
TailRotorOutputT<S> EvaluateTailRotorT(const ModelParameters& m, const TailRotorInputsT<S>& in) {
  const auto& tr = m.aircraft.tail_rotor;
  const Vector3T<S> arm = m.tail_rotor_position_m.cast<S>();
  const Vector3T<S> v = in.velocity_m_s + in.rates_rad_s.cross(arm);
  const double vt = m.tail_rotor_tip_speed_m_s;
  const S lambda_c = v.y() / vt;  // motion along the thrust axis acts like climb
  const double a_half = 0.5 * tr.solidity * tr.lift_slope_per_rad;
  // Newton on F(li) (increasing in li), from the hover estimate: converges in a few steps.
  const S blade_element_ct0 = a_half * (in.collective_rad / 3.0 - lambda_c / 2.0);
  const double lc = ValueOf(lambda_c), ct0 = ValueOf(blade_element_ct0);
  double li = std::copysign(std::sqrt(std::abs(ct0) / 2.0 + 1e-8), ct0);
  for (int it = 0; it < 30; ++it) {
    double f = 0, df = 0;
    InflowResidual<double>(li, lc, ct0, a_half, f, df);
    const double step = f / df;
    li -= step;
    if (std::abs(step) < 1e-13) break;
  }
  S inflow = S(li);
  if constexpr (!std::is_same_v<S, double>) {
    // One Newton step with the jets: its value stays li (F(li) ~ 0) and its derivative is exact.
    // Newton doubles the order that is exact, so jets of jets (second derivatives) take two.
    for (int step = 0; step < (kIsNestedJet<S> ? 2 : 1); ++step) {
      S f, df;
      InflowResidual<S>(inflow, lambda_c, blade_element_ct0, a_half, f, df);
      inflow = S(inflow - f / df);
      SetValue(inflow, li);
    }
  }
  const S ct = a_half * (in.collective_rad / 3.0 - (lambda_c + inflow) / 2.0);
  TailRotorOutputT<S> out;
  out.induced_inflow = inflow;
  out.thrust_N = ct * m.air_density * m.tail_rotor_area_m2 * vt * vt;
  out.force_N = Vector3T<S>(S(0.0), out.thrust_N, S(0.0));
  out.moment_about_cg_Nm = arm.cross(out.force_N);
  return out;
}

TailRotorOutput EvaluateTailRotor(const ModelParameters& m, const TailRotorInputs& in) {
  return EvaluateTailRotorT<double>(m, in);
}

template TailRotorOutputT<double> EvaluateTailRotorT(const ModelParameters&,
                                                     const TailRotorInputsT<double>&);
template TailRotorOutputT<DesignJet> EvaluateTailRotorT(const ModelParameters&,
                                                        const TailRotorInputsT<DesignJet>&);
template TailRotorOutputT<HalfJet> EvaluateTailRotorT(const ModelParameters&,
                                                      const TailRotorInputsT<HalfJet>&);
template TailRotorOutputT<WideJet> EvaluateTailRotorT(const ModelParameters&,
                                                      const TailRotorInputsT<WideJet>&);
template TailRotorOutputT<TangentJet> EvaluateTailRotorT(const ModelParameters&,
                                                         const TailRotorInputsT<TangentJet>&);

}  // namespace rotorhq
