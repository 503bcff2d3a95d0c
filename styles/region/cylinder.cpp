// region ID cylinder DIM c1 c2 radius lo hi [side in|out]
// Axis along DIM (x, y or z) through (c1, c2) = the other two coordinates in xyz order (x: y z,
// y: x z, z: x y); lo/hi along the axis are lengths, INF / -INF or EDGE. Capped ends.
// In 2D, `cylinder z cx cy r lo hi` is the disk of radius r about (cx, cy) (lo/hi ignored);
// `cylinder x|y` is its section by z = 0, a rectangle.
#include <cmath>

#include "region/region_util.hpp"

namespace cleave {
namespace {

using region_util::box_sdf;
using region_util::kInf;

class RegionCylinder : public Region {
 public:
  static constexpr const char* doc =
      "region ID cylinder x|y|z c1 c2 radius lo hi [side in|out]  (capped; lo/hi: length, INF, -INF or EDGE; "
      "in 2D `cylinder z cx cy r lo hi` is a disk)";

  explicit RegionCylinder(StyleArgs& a) : Region(a), dom_(&a.sim.domain) {
    std::string dim = a.args.choice("cylinder axis", {"x", "y", "z"});
    axis_ = dim == "x" ? 0 : dim == "y" ? 1 : 2;
    a1_ = axis_ == 0 ? 1 : 0;  // the two other axes, in xyz order
    a2_ = axis_ == 2 ? 1 : 2;
    c1_ = a.args.number("c1", Quantity::Length);
    c2_ = a.args.number("c2", Quantity::Length);
    r_ = a.args.number("radius", Quantity::Length, Check::Positive);
    region_util::read_range(a, "lo", "hi", axis_, lo_, hi_);
    if (a.sim.domain.dimension == 2 && axis_ != 2 && !(std::abs(c2_) < r_))
      a.cmd.fail(fmt::format("in 2D this cylinder misses the plane z = 0 (|c2| = {:g} >= radius {:g})", std::abs(c2_), r_));
    parse_common(a.args);
  }

  double shape_distance(double x, double y, double z) const override {
    const double p[3] = {x, y, z};
    if (dom_->dimension == 2) {
      if (axis_ == 2) return std::hypot(x - c1_, y - c2_) - r_;
      double w = half_section();
      if (w >= 0) {  // section by z = 0: axis range x [lo, hi] and a band of half-width w across it
        double q[2];
        q[axis_] = std::max(lo_ - p[axis_], p[axis_] - hi_);
        q[a1_] = std::abs(p[a1_] - c1_) - w;
        return box_sdf(q, 2);
      }
    }
    double qr = std::hypot(p[a1_] - c1_, p[a2_] - c2_) - r_;
    double qa = std::max(lo_ - p[axis_], p[axis_] - hi_);
    const double q[2] = {qr, qa};
    return box_sdf(q, 2);
  }

  void bounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const override {
    lo[axis_] = lo_;
    hi[axis_] = hi_;
    double r1 = r_, r2 = r_;
    if (dom_->dimension == 2 && axis_ != 2 && half_section() >= 0) r1 = half_section();
    lo[a1_] = c1_ - r1;
    hi[a1_] = c1_ + r1;
    lo[a2_] = c2_ - r2;
    hi[a2_] = c2_ + r2;
  }

  double measure(int dimension) const override {
    if (side_out) return -1;
    const double pi = 3.14159265358979323846;
    double v;
    if (dimension == 2)
      v = axis_ == 2 ? pi * r_ * r_ : (half_section() >= 0 ? 2 * half_section() * region_util::span(lo_, hi_) : 0.0);
    else
      v = pi * r_ * r_ * region_util::span(lo_, hi_);
    return std::isfinite(v) ? v : -1;
  }

 private:
  // Half-width of the section by z = 0 of a cylinder along x or y; -1 when it misses the plane.
  double half_section() const { return std::abs(c2_) < r_ ? std::sqrt(r_ * r_ - c2_ * c2_) : -1.0; }
  const Domain* dom_;
  int axis_ = 2, a1_ = 0, a2_ = 1;
  double c1_ = 0, c2_ = 0, r_ = 0, lo_ = -kInf, hi_ = kInf;
};

}  // namespace

CLEAVE_REGISTER(Region, "cylinder", RegionCylinder)

}  // namespace cleave
