#pragma once
// Physical constants in cgs (CODATA 2018 / IAU 2015 nominal values).
namespace onion::cgs {
inline constexpr double G = 6.67430e-8;              // cm^3 g^-1 s^-2
inline constexpr double k_B = 1.380649e-16;          // erg K^-1
inline constexpr double m_p = 1.67262192369e-24;     // g
inline constexpr double m_H = 1.6735575e-24;         // g, hydrogen atom
inline constexpr double m_e = 9.1093837015e-28;      // g
inline constexpr double h_planck = 6.62607015e-27;   // erg s
inline constexpr double eV = 1.602176634e-12;        // erg
inline constexpr double c = 2.99792458e10;           // cm s^-1
inline constexpr double sigma_T = 6.6524587321e-25;  // cm^2
inline constexpr double a_rad = 7.565733250e-15;     // erg cm^-3 K^-4, 4 sigma_SB / c
inline constexpr double M_sun = 1.98847e33;          // g
inline constexpr double R_sun = 6.957e10;            // cm
inline constexpr double pc = 3.0856775814913673e18;  // cm
inline constexpr double kpc = 1e3 * pc;
inline constexpr double Mpc = 1e6 * pc;
inline constexpr double km = 1e5;        // cm
inline constexpr double yr = 3.15576e7;  // s, Julian year
}  // namespace onion::cgs

namespace onion {
inline constexpr double pi = 3.14159265358979323846;
}
