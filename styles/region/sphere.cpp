// region ID sphere x y z radius [side in|out]
// In 2D the region is the section by z = 0: the disk of radius sqrt(r^2 - z^2) about (x, y).
#include <cmath>

#include "region/region_util.hpp"

namespace cleave {
namespace {

class RegionSphere : public Region {
 public:
  static constexpr const char* doc =
      "region ID sphere x y z radius [side in|out]  (in 2D its section by z = 0, a disk)";

  explicit RegionSphere(StyleArgs& a) : Region(a), dom_(&a.sim.domain) {
    c_[0] = a.args.number("x", Quantity::Length);
    c_[1] = a.args.number("y", Quantity::Length);
    size_t zpos = a.args.pos();
    c_[2] = a.args.number("z", Quantity::Length);
    r_ = a.args.number("radius", Quantity::Length, Check::Positive);
    if (a.sim.domain.dimension == 2 && !(std::abs(c_[2]) < r_))
      a.args.fail_at(zpos, fmt::format("in 2D the sphere misses the plane z = 0 (|z| = {:g} >= radius {:g})",
                                       std::abs(c_[2]), r_));
    parse_common(a.args);
  }

  double shape_distance(double x, double y, double z) const override {
    if (dom_->dimension == 2 && section_radius() > 0) return std::hypot(x - c_[0], y - c_[1]) - section_radius();
    double dx = x - c_[0], dy = y - c_[1], dz = z - c_[2];
    return std::sqrt(dx * dx + dy * dy + dz * dz) - r_;
  }

  void bounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const override {
    double rs = dom_->dimension == 2 && section_radius() > 0 ? section_radius() : r_;
    for (int d = 0; d < 3; ++d) {
      double r = d < 2 ? rs : r_;
      lo[d] = c_[d] - r;
      hi[d] = c_[d] + r;
    }
  }

  double measure(int dimension) const override {
    if (side_out) return -1;
    const double pi = 3.14159265358979323846;
    if (dimension == 2) return pi * section_radius() * section_radius();
    return 4.0 / 3.0 * pi * r_ * r_ * r_;
  }

 private:
  double section_radius() const { return std::abs(c_[2]) < r_ ? std::sqrt(r_ * r_ - c_[2] * c_[2]) : 0.0; }
  const Domain* dom_;
  double c_[3] = {0, 0, 0};
  double r_ = 0;
};

}  // namespace

CLEAVE_REGISTER(Region, "sphere", RegionSphere)

}  // namespace cleave
