#include "domain/region.hpp"

#include <cmath>

namespace cleave {

std::array<double, 3> Region::normal(double x, double y, double z, double h) const {
  std::array<double, 3> n{(distance(x + h, y, z) - distance(x - h, y, z)) / (2 * h),
                          (distance(x, y + h, z) - distance(x, y - h, z)) / (2 * h),
                          (distance(x, y, z + h) - distance(x, y, z - h)) / (2 * h)};
  double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0)
    for (double& c : n) c /= len;
  return n;
}

void Region::parse_common(Args& args) {
  while (!args.done()) {
    std::string kw = args.keyword({"side"});
    if (kw == "side") side_out = args.choice("side", {"in", "out"}) == "out";
  }
}

}  // namespace cleave
