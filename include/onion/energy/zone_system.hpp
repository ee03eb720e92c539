#pragma once
#include <cstddef>

// What the stiff integrators solve over one hydro step, as blocks: each zone contributes
// block_size() unknowns (today one, u; with a chemistry network, u and the species), with an
// explicit right-hand side (the work), an implicit one (cooling and heating; reactions) and the
// Jacobian of the implicit one. Zones exchange nothing within the energy step, so the
// Jacobian is one dense block per zone on the diagonal. The solvers see only this, one zone at
// a time (as one system, the zones would share one step size: docs/benchmarks.md, "The stiff
// solve per zone"). Each zone
// may have its own step length (EnergyStep::dt_zone); the system is built for zones that share
// one.
namespace onion::energy {

class ZoneSystem {
 public:
  virtual ~ZoneSystem() = default;

  [[nodiscard]] virtual std::size_t block_size() const = 0;
  [[nodiscard]] virtual std::size_t zones() const = 0;
  [[nodiscard]] std::size_t unknowns() const { return zones() * block_size(); }

  // y and f hold unknowns() values, zone after zone; t from 0 at the step's start. Each
  // returns 0, or -1 when an evaluation failed (recorded for the failure message): they are
  // called from C and cannot throw.
  virtual int explicit_rhs(double t, const double* y, double* f) = 0;
  virtual int implicit_rhs(double t, const double* y, double* f) = 0;
  // The whole right-hand side, implicit and explicit parts, for a solver that does not split
  // them (cvode).
  virtual int rhs(double t, const double* y, double* f) = 0;
  // zones() blocks of block_size()^2 values, each column-major, zone after zone: the
  // block-diagonal Jacobian.
  virtual int implicit_jacobian(double t, const double* y, double* blocks) = 0;
};

}  // namespace onion::energy
