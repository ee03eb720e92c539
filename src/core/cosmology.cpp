#include "onion/core/cosmology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "onion/core/constants.hpp"

namespace onion {

namespace {
void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("cosmology: {} must be positive and finite, got {}", what, v));
}
}  // namespace

EinsteinDeSitter::EinsteinDeSitter(double hubble0_code) : h0_(hubble0_code), t0_(0.0) {
  require_positive(hubble0_code, "H0");
  t0_ = 2.0 / (3.0 * h0_);
}

double EinsteinDeSitter::hubble(double t) const {
  require_positive(t, "t");
  return 2.0 / (3.0 * t);
}

double EinsteinDeSitter::time_of_redshift(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return t0_ * std::pow(1.0 + z, -1.5);
}

double EinsteinDeSitter::redshift_of_time(double t) const {
  require_positive(t, "t");
  return std::pow(t / t0_, -2.0 / 3.0) - 1.0;
}

double EinsteinDeSitter::background_density(double t) const {
  require_positive(t, "t");
  return 1.0 / (6.0 * pi * t * t);
}

double EinsteinDeSitter::growth_factor(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return 1.0 / (1.0 + z);
}

double EinsteinDeSitter::redshift_of_growth(double d) const {
  require_positive(d, "growth factor");
  return 1.0 / d - 1.0;
}

double Cosmology::virial_overdensity(double z) const {
  const double x = matter_fraction(z) - 1.0;
  if (lambda_free()) return 18.0 * pi * pi + 60.0 * x - 32.0 * x * x;  // Bryan & Norman eq (6)
  return 18.0 * pi * pi + 82.0 * x - 39.0 * x * x;
}

double Cosmology::critical_density(double t) const {
  const double h = hubble(t);
  return 3.0 * h * h / (8.0 * pi);
}

namespace {

// 16-point Gauss-Legendre on [-1, 1]: the positive nodes and their weights.
constexpr std::array<std::array<double, 2>, 8> kGauss16 = {{
    {0.095012509837637454, 0.18945061045506859},
    {0.28160355077925892, 0.18260341504492361},
    {0.45801677765722737, 0.16915651939500262},
    {0.61787624440264377, 0.14959598881657676},
    {0.755404408355003, 0.12462897125553403},
    {0.86563120238783176, 0.095158511682492591},
    {0.9445750230732326, 0.062253523938647706},
    {0.98940093499164994, 0.027152459411754037},
}};

// integral_0^top f(s) ds on panels at most 0.5 wide: the integrands below are analytic on and
// near [0, sqrt(a)], and 16 nodes on such a panel leave an error far below rounding.
template <class F>
double integrate_from_zero(double top, F&& f) {
  const int panels = std::max(1, static_cast<int>(std::ceil(top / 0.5)));
  const double half = 0.5 * top / panels;
  double sum = 0.0;
  for (int k = 0; k < panels; ++k) {
    const double mid = (2 * k + 1) * half;
    for (const auto& [x, w] : kGauss16) sum += w * (f(mid - half * x) + f(mid + half * x));
  }
  return sum * half;
}

// Below this scale factor and above its inverse the models are not asked for anything.
constexpr double kScaleMin = 1e-8;
constexpr double kScaleMax = 1e3;

}  // namespace

Friedmann::Friedmann(std::string name, double hubble0_code, double omega_m, double omega_lambda)
    : name_(std::move(name)),
      h0_(hubble0_code),
      omega_m_(omega_m),
      omega_lambda_(omega_lambda),
      omega_k_(1.0 - omega_m - omega_lambda) {
  require_positive(hubble0_code, "H0");
  require_positive(omega_m, "omega_m");
  if (!(omega_lambda >= 0.0) || !std::isfinite(omega_lambda))
    throw std::invalid_argument(
        fmt::format("cosmology: omega_lambda must be >= 0 and finite, got {}", omega_lambda));
  for (double a = kScaleMin; a <= kScaleMax; a *= 1.1)
    if (!(e_squared(a) > 0.0))
      throw std::invalid_argument(fmt::format(
          "cosmology: omega_m = {} and omega_lambda = {} stop the expansion at a = {:.3g}", omega_m,
          omega_lambda, a));
  t0_ = time_of_scale(1.0);
  d0_ = unnormalised_growth(1.0);
}

double Friedmann::e_squared(double a) const {
  return omega_m_ / (a * a * a) + omega_k_ / (a * a) + omega_lambda_;
}

// t(a) = (1/H0) integral_0^sqrt(a) 2 s^2 ds / sqrt(Omega_m + Omega_k s^2 + Omega_Lambda s^6),
// a' = s^2 in integral_0^a da' / (a' E(a')).
double Friedmann::time_of_scale(double a) const {
  const double integral = integrate_from_zero(std::sqrt(a), [&](double s) {
    const double s2 = s * s;
    return 2.0 * s2 / std::sqrt(cubed_e_squared(s2));
  });
  return integral / h0_;
}

// Newton's method in ln a on t(a) = t, dt/dln a = 1/H, from the matter-dominated a(t).
double Friedmann::scale_of_time(double t) const {
  require_positive(t, "t");
  if (t == last_t_) return last_a_;
  double x = (2.0 / 3.0) * std::log(1.5 * h0_ * std::sqrt(omega_m_) * t);
  for (int i = 0; i < 100; ++i) {
    const double a = std::exp(x);
    const double step = (time_of_scale(a) - t) * h0_ * std::sqrt(e_squared(a));
    x -= step;
    if (std::abs(step) < 1e-14) break;
  }
  last_t_ = t;
  last_a_ = std::exp(x);
  return last_a_;
}

double Friedmann::hubble(double t) const {
  return h0_ * std::sqrt(e_squared(scale_of_time(t)));
}

double Friedmann::time_of_redshift(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return time_of_scale(1.0 / (1.0 + z));
}

double Friedmann::redshift_of_time(double t) const {
  return 1.0 / scale_of_time(t) - 1.0;
}

double Friedmann::background_density(double t) const {
  const double a = scale_of_time(t);
  return omega_m_ * 3.0 * h0_ * h0_ / (8.0 * pi * a * a * a);
}

// integral_0^a da' / (a' E)^3 = integral_0^sqrt(a) 2 s^4 ds / (Omega_m + Omega_k s^2 +
// Omega_Lambda s^6)^(3/2).
double Friedmann::growth_integral(double a) const {
  return integrate_from_zero(std::sqrt(a), [&](double s) {
    const double s2 = s * s;
    const double p = cubed_e_squared(s2);
    return 2.0 * s2 * s2 / (p * std::sqrt(p));
  });
}

// Heath (1977): D = (5 Omega_m / 2) E(a) integral_0^a da' / (a' E)^3, which is a at small a.
double Friedmann::unnormalised_growth(double a) const {
  return 2.5 * omega_m_ * std::sqrt(e_squared(a)) * growth_integral(a);
}

// dln D / dln a = dln E / dln a + a / ((a E)^3 integral_0^a da' / (a' E)^3).
double Friedmann::growth_rate_at(double a) const {
  const double e2 = e_squared(a);
  const double dln_e = -(1.5 * omega_m_ / (a * a * a) + omega_k_ / (a * a)) / e2;
  const double ae = a * std::sqrt(e2);
  return dln_e + a / (ae * ae * ae * growth_integral(a));
}

double Friedmann::growth_factor(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return unnormalised_growth(1.0 / (1.0 + z)) / d0_;
}

// Newton's method in ln a on ln D(a) = ln d, dln D / dln a = f.
double Friedmann::redshift_of_growth(double d) const {
  require_positive(d, "growth factor");
  double x = std::log(d);  // D = a while matter dominates
  for (int i = 0; i < 100; ++i) {
    const double a = std::exp(x);
    const double step = std::log(unnormalised_growth(a) / (d * d0_)) / growth_rate_at(a);
    x -= step;
    if (std::abs(step) < 1e-14) break;
  }
  return std::exp(-x) - 1.0;
}

double Friedmann::growth_rate(double z) const {
  if (!(z > -1.0)) throw std::invalid_argument(fmt::format("cosmology: z = {} <= -1", z));
  return growth_rate_at(1.0 / (1.0 + z));
}

double Friedmann::matter_fraction(double z) const {
  const double a = 1.0 / (1.0 + z);
  return omega_m_ / (a * a * a * e_squared(a));
}

double hubble_to_code(double h0_km_s_Mpc, const Units& units) {
  require_positive(h0_km_s_Mpc, "H0");
  return h0_km_s_Mpc * cgs::km / cgs::Mpc * units.time_s();
}

CosmologyDefaults cosmology_defaults(const std::string& model) {
  if (model == "eds" || model == "einstein-de-sitter") return {kDefaultHubble0_km_s_Mpc, 1.0, 0.0};
  if (model == "lcdm") return {67.66, 0.3111, 1.0 - 0.3111};
  if (model == "open") return {70.0, 0.3, 0.0};
  throw std::invalid_argument(fmt::format("cosmology: unknown model \"{}\"", model));
}

std::unique_ptr<Cosmology> make_cosmology(const CosmologyParams& params, const Units& units) {
  const double h0 = hubble_to_code(params.h0_km_s_Mpc, units);
  if (params.model == "eds" || params.model == "einstein-de-sitter") {
    if (params.omega_m != 1.0 || params.omega_lambda != 0.0)
      throw std::invalid_argument(fmt::format(
          "cosmology: model \"{}\" needs omega_m = 1 and omega_lambda = 0 (got {} and {})",
          params.model, params.omega_m, params.omega_lambda));
    return std::make_unique<EinsteinDeSitter>(h0);
  }
  if (params.model == "lcdm") {
    if (std::abs(params.omega_m + params.omega_lambda - 1.0) > 1e-12)
      throw std::invalid_argument(fmt::format(
          "cosmology: model \"lcdm\" is flat: omega_lambda = 1 - omega_m (got omega_m = {} and "
          "omega_lambda = {})",
          params.omega_m, params.omega_lambda));
    return std::make_unique<Friedmann>("lcdm", h0, params.omega_m, params.omega_lambda);
  }
  if (params.model == "open") {
    if (params.omega_lambda != 0.0 || !(params.omega_m < 1.0))
      throw std::invalid_argument(fmt::format(
          "cosmology: model \"open\" needs omega_lambda = 0 and omega_m < 1 (got {} and {})",
          params.omega_lambda, params.omega_m));
    return std::make_unique<Friedmann>("open", h0, params.omega_m, 0.0);
  }
  throw std::invalid_argument(
      fmt::format("cosmology: unknown model \"{}\" (allowed: eds, einstein-de-sitter, lcdm, open)",
                  params.model));
}

}  // namespace onion
