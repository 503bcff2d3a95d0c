// Measurement manifests: the lab tests a model is calibrated against (YAML), and their measured curves
// (CSV). Every problem is an InputError naming the file and the line, as for a deck.
//
//   material: red sandstone
//   tests:
//     - name: ucs_45                        # unique (`id` is accepted too)
//       kind: ucs                           # ucs | brazilian
//       specimen: {width: 50mm, height: 100mm, thickness: 50mm}   # brazilian: {diameter: 50mm}
//       flaw: {dip_angle_deg: 45, length: 15mm, width: 1mm}       # or `flaw: none`
//       loading_rate: 1e-5                  # axial strain rate (1/s, `1e-5/s`) or platen speed (`0.05mm/s`)
//       curve: ucs_45.csv                   # optional: axial_strain, axial_stress_MPa[, lateral_strain]
//       results:                            # each {value: X, std: Y} (std optional) or a bare number
//         peak_strength_MPa: {value: 58.2, std: 2.0}
//         E_GPa: {value: 5.0, std: 0.3}
//
// Lengths take cleave's unit suffixes (50mm, 0.05m; a bare number is metres); the spellings of
// tools/cleave_study/study.py are accepted as well (id, width_mm, angle_deg, loading: {strain_rate_per_s}).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace cleave {

struct MeasuredValue {
  double value = 0;
  std::optional<double> std;  // one standard deviation, when the manifest gives it
  std::string method;         // E_GPa only: tangent | secant | ... (empty: the default)
  int line = 0;
};

struct LabTest {
  std::string name;
  std::string kind;                     // "ucs" or "brazilian"
  int line = 0;                         // where the test's entry starts
  double width = 0, height = 0;         // m (ucs); 0 when not given
  double diameter = 0;                  // m (brazilian; a cylinder's diameter for ucs)
  double thickness = 0;                 // m; 0 when not given
  bool has_flaw = false;
  double dip_angle_deg = 0, flaw_length = 0, flaw_width = 0;  // m
  std::optional<double> strain_rate;    // 1/s
  std::optional<double> platen_speed;   // m/s
  std::string curve;                    // as written (relative to the manifest's directory)
  std::map<std::string, MeasuredValue> results;
};

struct Manifest {
  std::string file;
  std::string material, source;
  std::vector<LabTest> tests;
};

// A measured curve (CSV): a header row naming the columns, then numbers; '#' lines are comments.
struct MeasuredCurve {
  std::vector<double> axial_strain, axial_stress;  // fraction, Pa
  std::vector<double> lateral_strain;              // empty when the file has no such column
};

// Parse and check manifest text; `file` names it in the errors. Curve files are not opened.
Manifest parse_manifest(const std::string& text, const std::string& file = "<manifest>");
// Read a manifest file and check that every curve it names exists and is a valid curve.
Manifest read_manifest(const std::string& path);
// Parse and check a curve's CSV text.
MeasuredCurve parse_curve(const std::string& text, const std::string& file = "<curve>");
MeasuredCurve read_curve(const std::string& path);
// parse_manifest for validation only (throws InputError on the first problem).
void validate_manifest(const std::string& text);

}  // namespace cleave
