#include "core/units.hpp"

#include <charconv>
#include <cmath>
#include <utility>

namespace cleave {

namespace {
struct Suffix {
  const char* text;
  double factor;
};
// Longest suffixes first within a kind so "mm" wins over "m".
constexpr Suffix kLength[] = {{"km", 1e3}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}, {"nm", 1e-9}, {"m", 1.0}};
constexpr Suffix kStress[] = {{"GPa", 1e9}, {"MPa", 1e6}, {"kPa", 1e3}, {"Pa", 1.0}};
constexpr Suffix kTime[] = {{"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}, {"s", 1.0}};
constexpr Suffix kVelocity[] = {{"mm/s", 1e-3}, {"m/s", 1.0}, {"mm/min", 1e-3 / 60.0}};
constexpr Suffix kDensity[] = {{"kg/m3", 1.0}, {"g/cm3", 1e3}};
constexpr Suffix kForce[] = {{"MN", 1e6}, {"kN", 1e3}, {"N", 1.0}};
constexpr Suffix kStiffness[] = {{"N/m", 1.0}, {"kN/m", 1e3}, {"MN/m", 1e6}};
constexpr Suffix kAngle[] = {{"deg", 1.0}};

std::pair<const Suffix*, size_t> table(Quantity q) {
  switch (q) {
    case Quantity::Length: return {kLength, std::size(kLength)};
    case Quantity::Stress: return {kStress, std::size(kStress)};
    case Quantity::Time: return {kTime, std::size(kTime)};
    case Quantity::Velocity: return {kVelocity, std::size(kVelocity)};
    case Quantity::Density: return {kDensity, std::size(kDensity)};
    case Quantity::Force: return {kForce, std::size(kForce)};
    case Quantity::Stiffness: return {kStiffness, std::size(kStiffness)};
    case Quantity::Angle: return {kAngle, std::size(kAngle)};
    default: return {nullptr, 0};
  }
}
}  // namespace

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::Length: return "length";
    case Quantity::Stress: return "stress";
    case Quantity::Time: return "time";
    case Quantity::Velocity: return "velocity";
    case Quantity::Density: return "density";
    case Quantity::Force: return "force";
    case Quantity::Stiffness: return "stiffness";
    case Quantity::Angle: return "angle";
    default: return "number";
  }
}

std::string si_unit(Quantity q) {
  switch (q) {
    case Quantity::Length: return "m";
    case Quantity::Stress: return "Pa";
    case Quantity::Time: return "s";
    case Quantity::Velocity: return "m/s";
    case Quantity::Density: return "kg/m^3";
    case Quantity::Force: return "N";
    case Quantity::Stiffness: return "N/m";
    case Quantity::Angle: return "deg";
    default: return "";
  }
}

std::optional<double> parse_double(std::string_view tok) {
  if (tok.empty()) return std::nullopt;
  if (tok.front() == '+') tok.remove_prefix(1);
  double v = 0;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_int(std::string_view tok) {
  if (tok.empty()) return std::nullopt;
  if (tok.front() == '+') tok.remove_prefix(1);
  long long v = 0;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_quantity(std::string_view tok, Quantity q, std::string* why) {
  if (auto v = parse_double(tok)) return v;
  // Split the numeric prefix from the suffix.
  double v = 0;
  std::string_view num = tok;
  if (!num.empty() && num.front() == '+') num.remove_prefix(1);
  auto [p, ec] = std::from_chars(num.data(), num.data() + num.size(), v);
  if (ec != std::errc() || p == num.data()) {
    if (why) *why = "expected a number";
    return std::nullopt;
  }
  std::string_view suf(p, num.data() + num.size() - p);
  auto [tab, n] = table(q);
  for (size_t i = 0; i < n; ++i)
    if (suf == tab[i].text) return v * tab[i].factor;
  if (why) {
    if (n == 0) {
      *why = "expected a plain number, found unit suffix '" + std::string(suf) + "'";
    } else {
      std::string list;
      for (size_t i = 0; i < n; ++i) list += std::string(i ? ", " : "") + tab[i].text;
      *why = "unknown " + std::string(quantity_name(q)) + " unit '" + std::string(suf) + "' (allowed: " + list + ")";
    }
  }
  return std::nullopt;
}

}  // namespace cleave
