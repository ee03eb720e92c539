#pragma once
#include <ostream>
#include <string>

#include "onion/cooling/cooling_options.hpp"
#include "onion/core/constants.hpp"
#include "onion/core/enum_names.hpp"
#include "onion/core/units.hpp"
#include "onion/energy/integrator.hpp"

// `onion parcel`: one gas parcel cooled by the cooling model of the [cooling] keys through one
// of the energy integrators, stepped as the step loop would step a zone, so that the
// integrators can be checked against exact answers (validation/energy/): isochoric cooling,
// t(T) = int rho du / (Lambda - Gamma), and isobaric, t(T) = int gamma rho du / (Lambda - Gamma)
// at rho = p / ((gamma - 1) u).
namespace onion::energy {

// isobaric: compressed at each step to keep the pressure of the start, with its p dV work.
enum class ParcelMode { isochoric, isobaric };
inline constexpr EnumNames<ParcelMode, 2> parcel_mode_names{{"isochoric", "isobaric"}};

struct ParcelRequest {
  double n_H = 1.0;      // initial hydrogen density, cm^-3
  double T0 = 1e6;       // initial temperature, K
  double T_end = 1.1e4;  // stop once T <= T_end, K
  double t_stop = 0.0;   // if > 0, also stop at this time (s), the last step shortened to it
  // The step, in units of the initial cooling time t_cool(rho0, u0) = rho u / |Gamma - Lambda|:
  // fixed, as a hydro step set by other criteria would be. An integrator that needs the
  // cooling timestep (explicit) takes the smaller of this and eq (21) with c_cool.
  double dt = 0.01;
  double c_cool = 0.1;  // c_c of eq (21) ([scheme] c_cool)
  ParcelMode mode = ParcelMode::isochoric;
  double z = 0.0;  // redshift of the rates
  IntegratorOptions integrator;
  CoolingOptions cooling;               // the physics and the method ([cooling] keys)
  double gamma = 5.0 / 3.0;             // [gas] gamma
  Units units{cgs::R_sun, cgs::M_sun};  // the code units the integrator works in ([units] keys)
};

// Cools the parcel and writes CSV: '#' lines saying what was computed and the units, the header
// t,T,u,rho,t_cool,e_rad,work and one row per step (the first at t = 0), and a last '#' line
// with the integrator's statistics. t s, T K, u erg g^-1, rho g cm^-3, t_cool s (at the row's
// state), e_rad and work erg g^-1 (radiated by, and done on, the parcel since t = 0).
//
// Isobaric: the pressure p0 of the start is kept by compressing the parcel at the end of each
// step to the density at which its energy at the start of the step has pressure p0,
// rho^{n+1} = p0 / ((gamma - 1) u^n), with the work of eq (14) at the pressure of the start
// of the step, w = -p^n (1/rho^{n+1} - 1/rho^n). The compression lags the cooling by a step,
// as a hydro code's does (the pressure deficit that cooling opens drives the next step's
// compression): first order in dt, for every integrator.
//
// Throws InputError for a request out of range (the message names the option) or a parcel
// that heats at T0, NumericalError if the integrator fails or T_end is not reached in 10^6
// steps (with a UV background, when the equilibrium temperature lies above T_end).
void write_parcel(std::ostream& out, const ParcelRequest& request);

}  // namespace onion::energy
