// delete_region ID: removes every particle whose centre is inside the region (the PFC way of
// cutting a flaw: delete the particles inside its outline). Bonds to them go too. A region that
// removes nothing is an error: a flaw that misses the specimen is a deck mistake.
#include <fmt/format.h>

#include "core/simulation.hpp"

namespace cleave {
namespace {

void cmd_delete_region(Simulation& sim, const Command& c) {
  Args a(c);
  const Region& reg = sim.region(c, 0);
  a.word("region ID");
  a.expect_end();
  auto& p = sim.particles;
  std::vector<char> kill(p.size(), 0);
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (reg.inside(p.x[i], p.y[i], p.z[i])) {
      kill[i] = 1;
      ++n;
    }
  if (n == 0)
    c.fail_at(0, fmt::format("region '{}' removed no particles (does the flaw miss the specimen? {} particles exist)",
                             reg.id, p.size()));
  p.remove(kill);
  sim.particles_changed();
  sim.message(fmt::format("delete_region: deleted {} particles inside region '{}' ({} remain)", n, reg.id, p.size()));
}

}  // namespace

CLEAVE_COMMAND("delete_region", cmd_delete_region, "delete_region REGION-ID  (removes the particles whose centre is inside)")

}  // namespace cleave
