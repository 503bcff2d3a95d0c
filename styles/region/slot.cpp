// region ID slot cx cy cz length L width W [angle DEG] [depth D] [side in|out]
// A rectangle centred at (cx, cy) with its length L along the direction at DEG degrees
// (counter-clockwise) from the x axis in the xy plane and its width W across it; the ends are
// square (the flaw outline of the PFC models: a thin rectangle). In 3D it is a through-slot,
// unbounded in z, unless `depth D` makes it a box of thickness D centred on cz. In 2D cz is
// ignored (with depth, |cz| <= D/2 is required so the slot meets z = 0). The signed distance is
// the exact distance of the rotated rectangle (box).
#include <cmath>
#include <numbers>

#include "region/region_util.hpp"

namespace cleave {
namespace {

using region_util::box_sdf;
using region_util::kInf;

class RegionSlot : public Region {
 public:
  static constexpr const char* doc =
      "region ID slot cx cy cz length L width W [angle DEG] [depth D] [side in|out]  (rectangle with square "
      "ends, length along DEG from the x axis; 3D: through in z unless depth D)";

  explicit RegionSlot(StyleArgs& a) : Region(a), dom_(&a.sim.domain) {
    c_[0] = a.args.number("cx", Quantity::Length);
    c_[1] = a.args.number("cy", Quantity::Length);
    c_[2] = a.args.number("cz", Quantity::Length);
    bool have_len = false, have_wid = false, have_ang = false, have_dep = false;
    double deg = 0;
    while (!a.args.done() && !a.args.peek_is("side")) {
      size_t kpos = a.args.pos();
      std::string kw = a.args.keyword({"length", "width", "angle", "depth", "side"});
      auto once = [&](bool& seen) {
        if (seen) a.args.fail_at(kpos, "slot keyword '" + kw + "' given twice");
        seen = true;
      };
      if (kw == "length") { once(have_len); len_ = a.args.number("length", Quantity::Length, Check::Positive); }
      else if (kw == "width") { once(have_wid); wid_ = a.args.number("width", Quantity::Length, Check::Positive); }
      else if (kw == "angle") { once(have_ang); deg = a.args.number("angle", Quantity::Angle); }
      else if (kw == "depth") { once(have_dep); dep_ = a.args.number("depth", Quantity::Length, Check::Positive); }
    }
    if (!have_len) a.cmd.fail("region slot needs `length L`");
    if (!have_wid) a.cmd.fail("region slot needs `width W`");
    double rad = deg * std::numbers::pi / 180.0;
    cos_ = std::cos(rad);
    sin_ = std::sin(rad);
    // Exact values at the right angles keep axis-aligned slots exactly axis-aligned.
    double m = std::fmod(deg, 360.0);
    if (m < 0) m += 360.0;
    if (m == 0) { cos_ = 1; sin_ = 0; }
    else if (m == 90) { cos_ = 0; sin_ = 1; }
    else if (m == 180) { cos_ = -1; sin_ = 0; }
    else if (m == 270) { cos_ = 0; sin_ = -1; }
    if (a.sim.domain.dimension == 2 && !section_nonempty())
      a.cmd.fail(fmt::format("in 2D the slot misses the plane z = 0 (|cz| = {:g} > depth/2 = {:g})", std::abs(c_[2]),
                             dep_ / 2));
    parse_common(a.args);
  }

  double shape_distance(double x, double y, double z) const override {
    double dx = x - c_[0], dy = y - c_[1];
    double u = dx * cos_ + dy * sin_, v = -dx * sin_ + dy * cos_;
    double q[3] = {std::abs(u) - 0.5 * len_, std::abs(v) - 0.5 * wid_,
                   std::isfinite(dep_) ? std::abs(z - c_[2]) - 0.5 * dep_ : -kInf};
    if (dom_->dimension == 2 && section_nonempty()) return box_sdf(q, 2);
    return box_sdf(q, 3);
  }

  void bounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const override {
    double hx = std::abs(cos_) * 0.5 * len_ + std::abs(sin_) * 0.5 * wid_;
    double hy = std::abs(sin_) * 0.5 * len_ + std::abs(cos_) * 0.5 * wid_;
    double hz = 0.5 * dep_;  // inf without depth
    lo = {c_[0] - hx, c_[1] - hy, c_[2] - hz};
    hi = {c_[0] + hx, c_[1] + hy, c_[2] + hz};
  }

  double measure(int dimension) const override {
    if (side_out) return -1;
    if (dimension == 2) return section_nonempty() ? len_ * wid_ : 0.0;
    return std::isfinite(dep_) ? len_ * wid_ * dep_ : -1;
  }

 private:
  bool section_nonempty() const { return !std::isfinite(dep_) || std::abs(c_[2]) <= 0.5 * dep_; }
  const Domain* dom_;
  double c_[3] = {0, 0, 0};
  double len_ = 0, wid_ = 0, dep_ = kInf;
  double cos_ = 1, sin_ = 0;
};

}  // namespace

CLEAVE_REGISTER(Region, "slot", RegionSlot)

}  // namespace cleave
