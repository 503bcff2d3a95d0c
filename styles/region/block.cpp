// region ID block xlo xhi ylo yhi zlo zhi [side in|out]
// Bounds are lengths, INF / -INF (unbounded) or EDGE (the box face). In 2D the block is the
// rectangle [xlo,xhi] x [ylo,yhi] (its z range must contain z = 0).
#include <cmath>

#include "region/region_util.hpp"

namespace cleave {
namespace {

using region_util::box_sdf;

class RegionBlock : public Region {
 public:
  static constexpr const char* doc =
      "region ID block xlo xhi ylo yhi zlo zhi [side in|out]  (bounds: length, INF, -INF or EDGE; in 2D the "
      "rectangle xlo..xhi x ylo..yhi, z range must contain 0)";

  explicit RegionBlock(StyleArgs& a) : Region(a), dom_(&a.sim.domain) {
    static const char* names[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
    size_t zpos = 0;
    for (int d = 0; d < 3; ++d) {
      if (d == 2) zpos = a.args.pos();
      region_util::read_range(a, names[d][0], names[d][1], d, lo_[d], hi_[d]);
    }
    if (a.sim.domain.dimension == 2 && !section_nonempty())
      a.args.fail_at(zpos, fmt::format("in 2D the block's z range [{:g}, {:g}] must contain z = 0", lo_[2], hi_[2]));
    parse_common(a.args);
  }

  double shape_distance(double x, double y, double z) const override {
    const double p[3] = {x, y, z};
    double q[3];
    bool planar = dom_->dimension == 2 && section_nonempty();
    for (int d = 0; d < 3; ++d) q[d] = std::max(lo_[d] - p[d], p[d] - hi_[d]);
    if (planar) return box_sdf(q, 2);
    return box_sdf(q, 3);
  }

  void bounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const override {
    lo = lo_;
    hi = hi_;
  }

  double measure(int dimension) const override {
    if (side_out) return -1;
    double a = region_util::span(lo_[0], hi_[0]) * region_util::span(lo_[1], hi_[1]);
    if (dimension == 2) return section_nonempty() ? (std::isfinite(a) ? a : -1) : 0.0;
    double v = a * region_util::span(lo_[2], hi_[2]);
    return std::isfinite(v) ? v : -1;
  }

 private:
  bool section_nonempty() const { return lo_[2] <= 0.0 && hi_[2] >= 0.0; }
  const Domain* dom_;
  std::array<double, 3> lo_{}, hi_{};
};

}  // namespace

CLEAVE_REGISTER(Region, "block", RegionBlock)

}  // namespace cleave
