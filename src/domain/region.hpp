// A region is a signed-distance shape: negative inside, positive outside, zero on the surface.
// Signed distances compose (union = min, intersection = max, side out = negation) and tell the
// packing generator how far a particle pokes out of its container.
#pragma once
#include <array>
#include <string>

#include "core/registry.hpp"

namespace cleave {

class Region {
 public:
  static constexpr const char* kind = "region";
  explicit Region(StyleArgs& a) : id(a.id) {}
  virtual ~Region() = default;

  // Signed distance of the style's own shape (before `side out`).
  virtual double shape_distance(double x, double y, double z) const = 0;
  // Axis-aligned bounds of the inside (for `side in`); used to seed packings and check the box.
  virtual void bounds(std::array<double, 3>& lo, std::array<double, 3>& hi) const = 0;
  // Area (2D, in the xy plane) or volume (3D) of the inside, for porosity; -1 when unknown.
  virtual double measure(int dimension) const { return -1; }

  double distance(double x, double y, double z) const {
    double d = shape_distance(x, y, z);
    return side_out ? -d : d;
  }
  bool inside(double x, double y, double z) const { return distance(x, y, z) <= 0.0; }
  // Outward normal by central differences of the distance (regions need not give one).
  std::array<double, 3> normal(double x, double y, double z, double h) const;

  std::string id;
  bool side_out = false;

 protected:
  // Trailing options shared by every region style: `side in|out`. Call at the end of the ctor.
  void parse_common(Args& args);
};

}  // namespace cleave
