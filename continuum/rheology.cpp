#include "continuum/rheology.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/error.hpp"

namespace grainbridge::continuum {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// Shear rate from an inertial number at the pressure that sets the time scale (section 3.1).
double shear_rate_from_inertial_number(double inertial_number, double pressure, const Grains& grains) {
  return inertial_number * std::sqrt(pressure / grains.density) / grains.diameter;
}

double inertial_time_factor(double pressure, const Grains& grains) {
  return std::sqrt(pressure / grains.density) / grains.diameter;
}

// Form A: tau = mu(I) P + c.
class CohesiveStress final : public Rheology {
 public:
  CohesiveStress(MuICoefficients mu, Grains grains, double cohesion)
      : mu_(mu), grains_(grains), c_(cohesion) {}
  double yield_ratio(double p) const override { return mu_.mu_s + c_ / p; }
  double limit_ratio(double p) const override { return mu_.mu_2 + c_ / p; }
  double shear_rate(double p, double tau) const override {
    return shear_rate_from_inertial_number(mu_.inertial_number((tau - c_) / p), p, grains_);
  }
  double shear_rate_dtau(double p, double tau) const override {
    return mu_.inertial_number_dmu((tau - c_) / p) / p * inertial_time_factor(p, grains_);
  }
  RateAndSlope shear_rate_and_dtau(double p, double tau) const override {
    const double mu = (tau - c_) / p, time_factor = inertial_time_factor(p, grains_);
    return {mu_.inertial_number(mu) * time_factor, mu_.inertial_number_dmu(mu) / p * time_factor};
  }
  double yield_pressure(double t) const override {
    if (t <= mu_.mu_s) return infinity;
    return c_ / (t - mu_.mu_s);
  }
  double stress_ratio_for_shear_rate(double p, double rate) const override {
    return mu_.friction(rate / inertial_time_factor(p, grains_)) + c_ / p;
  }
  std::string describe() const override {
    std::ostringstream out;
    out << "mu(I) + cohesion c = " << c_ << " Pa";
    return out.str();
  }

 private:
  MuICoefficients mu_;
  Grains grains_;
  double c_;
};

// Form B: tau = mu(I_eff) P_eff, P_eff = P + sigma_c.
class EffectivePressure final : public Rheology {
 public:
  EffectivePressure(MuICoefficients mu, Grains grains, double sigma_c)
      : mu_(mu), grains_(grains), sigma_c_(sigma_c) {}
  double yield_ratio(double p) const override { return mu_.mu_s * (p + sigma_c_) / p; }
  double limit_ratio(double p) const override { return mu_.mu_2 * (p + sigma_c_) / p; }
  double shear_rate(double p, double tau) const override {
    const double p_eff = p + sigma_c_;
    return shear_rate_from_inertial_number(mu_.inertial_number(tau / p_eff), p_eff, grains_);
  }
  double shear_rate_dtau(double p, double tau) const override {
    const double p_eff = p + sigma_c_;
    return mu_.inertial_number_dmu(tau / p_eff) / p_eff * inertial_time_factor(p_eff, grains_);
  }
  double yield_pressure(double t) const override {
    if (t <= mu_.mu_s) return infinity;
    return mu_.mu_s * sigma_c_ / (t - mu_.mu_s);
  }
  double stress_ratio_for_shear_rate(double p, double rate) const override {
    const double p_eff = p + sigma_c_;
    return mu_.friction(rate / inertial_time_factor(p_eff, grains_)) * p_eff / p;
  }
  std::string describe() const override {
    std::ostringstream out;
    out << "mu(I) with effective pressure P + " << sigma_c_ << " Pa";
    return out.str();
  }

 private:
  MuICoefficients mu_;
  Grains grains_;
  double sigma_c_;
};

// Form C: coefficients interpolated linearly in eta = sigma*/P, clamped at the table ends.
class Tabulated final : public Rheology {
 public:
  Tabulated(std::vector<CohesionRow> rows, Grains grains, double capillary_stress)
      : rows_(std::move(rows)), grains_(grains), sigma_star_(capillary_stress) {}
  double yield_ratio(double p) const override { return at(p).mu_s; }
  double limit_ratio(double p) const override { return at(p).mu_2; }
  double shear_rate(double p, double tau) const override {
    return shear_rate_from_inertial_number(at(p).inertial_number(tau / p), p, grains_);
  }
  double shear_rate_dtau(double p, double tau) const override {
    return at(p).inertial_number_dmu(tau / p) / p * inertial_time_factor(p, grains_);
  }
  std::string describe() const override { return "mu(I) with coefficients tabulated in eta = F0/(d^2 P)"; }

 private:
  MuICoefficients at(double p) const {
    const double eta = p > 0.0 ? sigma_star_ / p : infinity;
    if (eta <= rows_.front().eta) return rows_.front().coefficients;
    if (eta >= rows_.back().eta) return rows_.back().coefficients;
    const auto hi = std::upper_bound(rows_.begin(), rows_.end(), eta,
                                     [](double e, const CohesionRow& row) { return e < row.eta; });
    const auto lo = hi - 1;
    const double w = (eta - lo->eta) / (hi->eta - lo->eta);
    const auto mix = [w](double a, double b) { return a + w * (b - a); };
    return {mix(lo->coefficients.mu_s, hi->coefficients.mu_s),
            mix(lo->coefficients.mu_2, hi->coefficients.mu_2),
            mix(lo->coefficients.I_0, hi->coefficients.I_0)};
  }

  std::vector<CohesionRow> rows_;
  Grains grains_;
  double sigma_star_;
};

void check_coefficients(const MuICoefficients& mu, const std::string& where) {
  if (!(mu.mu_s > 0.0 && mu.mu_2 > mu.mu_s && mu.I_0 > 0.0))
    throw InputError(where + ": expected 0 < mu_s < mu_2 and I_0 > 0");
}

}  // namespace

double MuICoefficients::friction(double inertial_number) const {
  return mu_s + (mu_2 - mu_s) / (I_0 / inertial_number + 1.0);
}

double MuICoefficients::inertial_number(double mu) const {
  if (mu <= mu_s) return 0.0;
  if (mu >= mu_2) return infinity;
  return I_0 * (mu - mu_s) / (mu_2 - mu);
}

double MuICoefficients::inertial_number_dmu(double mu) const {
  if (mu <= mu_s) return 0.0;
  if (mu >= mu_2) return infinity;
  return I_0 * (mu_2 - mu_s) / ((mu_2 - mu) * (mu_2 - mu));
}

// Bisection in P on a log scale: yield_ratio(P) decreases from the surface (P -> 0) downwards.
double Rheology::yield_pressure(double t) const {
  double lo = 1e-12;
  double hi = 1e12;
  if (yield_ratio(hi) >= t) return infinity;
  if (yield_ratio(lo) < t) return 0.0;
  for (int k = 0; k < 200 && hi / lo > 1.0 + 1e-15; ++k) {
    const double mid = std::sqrt(lo * hi);
    (yield_ratio(mid) >= t ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

// Safeguarded Newton in t between the yield and the limit ratio; the shear rate is monotone in tau.
double Rheology::stress_ratio_for_shear_rate(double p, double target) const {
  double lo = yield_ratio(p);
  double hi = limit_ratio(p);
  if (target <= 0.0) return lo;
  double t = 0.5 * (lo + hi);
  for (int k = 0; k < 200; ++k) {
    const double f = shear_rate(p, t * p) - target;
    if (f > 0.0)
      hi = t;
    else
      lo = t;
    if (hi - lo <= 1e-15 * std::abs(hi)) break;
    const double slope = shear_rate_dtau(p, t * p) * p;
    double next = (std::isfinite(f) && slope > 0.0 && std::isfinite(slope)) ? t - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * std::abs(t)) {
      t = next;
      break;
    }
    t = next;
  }
  return t;
}

std::unique_ptr<Rheology> make_rheology(const RheologySpec& spec, const Grains& grains,
                                        double capillary_stress) {
  if (!(grains.diameter > 0.0 && grains.density > 0.0))
    throw InputError("grains: expected diameter and density > 0");
  switch (spec.form) {
    case RheologyForm::cohesive_stress:
      check_coefficients(spec.dry, "rheology");
      return std::make_unique<CohesiveStress>(spec.dry, grains, spec.kappa_c * capillary_stress);
    case RheologyForm::effective_pressure:
      check_coefficients(spec.dry, "rheology");
      return std::make_unique<EffectivePressure>(spec.dry, grains, spec.kappa_p * capillary_stress);
    case RheologyForm::tabulated: {
      if (spec.table.empty()) throw InputError("rheology table: expected at least one row");
      for (std::size_t k = 0; k < spec.table.size(); ++k) {
        check_coefficients(spec.table[k].coefficients, "rheology table row " + std::to_string(k + 1));
        if (k > 0 && !(spec.table[k].eta > spec.table[k - 1].eta))
          throw InputError("rheology table: expected eta strictly increasing");
      }
      return std::make_unique<Tabulated>(spec.table, grains, capillary_stress);
    }
  }
  throw InputError("rheology: unknown form");
}

}  // namespace grainbridge::continuum
