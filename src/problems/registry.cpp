#include "onion/problems/problem.hpp"

// Every problem, one line each; each is defined in its own file. Their sections appear in the
// key registry (and `onion keys`, the table in docs/input.md) in this order.
namespace onion::problems {

const Problem& polytrope_problem();
const Problem& table_problem();
const Problem& tophat_problem();
const Problem& gaussian_problem();
const Problem& peak_problem();
const Problem& noh_problem();
const Problem& sedov_problem();

const std::vector<const Problem*>& registry() {
  static const std::vector<const Problem*> all = {
      &polytrope_problem(), &table_problem(), &tophat_problem(), &gaussian_problem(),
      &peak_problem(),      &noh_problem(),   &sedov_problem(),
  };
  return all;
}

}  // namespace onion::problems
