// energy::RateMemo: kept rates are the model's bits, only changed zones are evaluated again,
// and the redshift is part of the key exactly where the model depends on it.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <doctest/doctest.h>

#include "onion/cooling/cooling_model.hpp"
#include "onion/core/error.hpp"
#include "onion/energy/rate_memo.hpp"
#include "onion/input/options.hpp"

using namespace onion;

namespace {

// Gamma - Lambda = -rho u (1 + z) where redshift matters, -rho u where not; counts its calls.
class CountingModel final : public cooling::CoolingModel {
 public:
  explicit CountingModel(bool z_dependent) : z_dependent_(z_dependent) {}
  void set_redshift(double z) override { z_ = z; }
  [[nodiscard]] double redshift() const override { return z_; }
  [[nodiscard]] bool depends_on_redshift() const override { return z_dependent_; }
  [[nodiscard]] cooling::NetRate net_rate(double rho, double u) const override {
    cooling::check_density_and_energy(rho, u);
    ++calls;
    return {-rho * u * (z_dependent_ ? 1.0 + z_ : 1.0), 0.0};
  }
  [[nodiscard]] double temperature(double, double u) const override { return u; }
  [[nodiscard]] cooling::ThermalSummary evaluate(double, double) const override { return {}; }
  [[nodiscard]] std::string_view name() const override { return "counting"; }
  mutable long calls = 0;

 private:
  bool z_dependent_;
  double z_ = 0.0;
};

}  // namespace

TEST_CASE("kept rates are the model's, in code units, and only changed zones are evaluated") {
  CountingModel model(false);
  const cooling::CodeUnitScales scales{2.0, 3.0, 4.0};
  std::vector<double> rho{1.0, 2.0, 3.0}, u{0.5, 0.25, 0.125};
  const std::vector<std::size_t> want{0, 2}, all{0, 1, 2};
  energy::RateMemo memo;
  long evals = 0;
  std::span<const double> r = memo.rates(model, scales, rho, u, want, evals);
  CHECK(evals == 2);
  CHECK(r[0] == -(1.0 * 2.0) * (0.5 * 3.0) / 4.0);
  CHECK(std::isnan(r[1]));  // not asked
  CHECK(r[2] == -(3.0 * 2.0) * (0.125 * 3.0) / 4.0);

  r = memo.rates(model, scales, rho, u, all, evals);  // every zone: only zone 1 is new
  CHECK(evals == 3);
  CHECK(model.calls == 3);
  CHECK(r[1] == -(2.0 * 2.0) * (0.25 * 3.0) / 4.0);

  const std::vector<std::size_t> first{0};
  r = memo.rates(model, scales, rho, u, first, evals);  // kept, and the others not asked now
  CHECK(evals == 3);
  CHECK(std::isnan(r[1]));
  CHECK(std::isnan(r[2]));

  u[2] = 0.0625;  // one zone changed: one evaluation, the others kept
  r = memo.rates(model, scales, rho, u, all, evals);
  CHECK(evals == 4);
  CHECK(r[2] == -(3.0 * 2.0) * (0.0625 * 3.0) / 4.0);
  CHECK(r[0] == -(1.0 * 2.0) * (0.5 * 3.0) / 4.0);

  rho.pop_back();  // a zone left (frozen): nothing kept is trusted by position
  u.pop_back();
  const std::vector<std::size_t> two{0, 1};
  r = memo.rates(model, scales, rho, u, two, evals);
  CHECK(evals == 6);
}

TEST_CASE("the redshift is part of the key where the model depends on it") {
  const cooling::CodeUnitScales scales{};
  const std::vector<double> rho{1.0}, u{2.0};
  const std::vector<std::size_t> one{0};
  for (const bool z_dependent : {false, true}) {
    CAPTURE(z_dependent);
    CountingModel model(z_dependent);
    energy::RateMemo memo;
    long evals = 0;
    model.set_redshift(3.0);
    (void)memo.rates(model, scales, rho, u, one, evals);
    model.set_redshift(2.0);
    const double rate = memo.rates(model, scales, rho, u, one, evals)[0];
    CHECK(evals == (z_dependent ? 2 : 1));
    CHECK(rate == model.net_rate(1.0, 2.0).rate);
  }
}

TEST_CASE("a bad state throws and is not kept") {
  CountingModel model(false);
  const cooling::CodeUnitScales scales{};
  energy::RateMemo memo;
  long evals = 0;
  std::vector<double> rho{1.0}, u{-1.0};
  const std::vector<std::size_t> one{0};
  CHECK_THROWS_AS((void)memo.rates(model, scales, rho, u, one, evals), NumericalError);
  u[0] = 1.0;
  CHECK(memo.rates(model, scales, rho, u, one, evals)[0] == -1.0);
}

TEST_CASE("the primordial tables depend on redshift only through Compton or a background") {
  CoolingOptions o;
  CHECK_FALSE(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
  o.he_excitation = true;
  CHECK_FALSE(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
  o.compton = true;
  CHECK(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
  o.compton = false;
  o.uvb = UvbKind::power_law;
  CHECK(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
  o.method = CoolingMethod::direct;
  CHECK(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
  o.uvb = UvbKind::none;
  CHECK_FALSE(cooling::make_cooling_model(o, 5.0 / 3.0)->depends_on_redshift());
}

TEST_CASE("a memo restored from what it saved keeps its rates: a restart counts the same") {
  CountingModel model(false);
  const cooling::CodeUnitScales scales{};
  const std::vector<double> rho{1.0, 2.0}, u{3.0, 4.0};
  const std::vector<std::size_t> both{0, 1};
  energy::RateMemo memo, restored, empty;
  long evals = 0;
  (void)memo.rates(model, scales, rho, u, both, evals);
  restored.restore(memo.saved());
  long after = 0;
  CHECK(restored.rates(model, scales, rho, u, both, after)[1] == -8.0);
  CHECK(after == 0);
  empty.restore({});
  CHECK(empty.rates(model, scales, rho, u, both, after)[0] == -3.0);
  CHECK(after == 2);
  const std::vector<double> bad{1.0, 2.0};
  CHECK_THROWS_AS(restored.restore(bad), std::invalid_argument);
}
