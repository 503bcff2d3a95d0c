// Measurement manifests (src/study/manifest.hpp): a good manifest reads back with SI values, and every
// mistake is an InputError with the manifest's line and a message in words.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "study/manifest.hpp"

namespace cleave {
namespace {

const char* kGood = R"(material: red sandstone
source: lab, 2026
tests:
  - name: ucs_intact
    kind: ucs
    specimen: {width: 50mm, height: 100mm, thickness: 50mm}
    flaw: none
    loading_rate: 1e-5
    results:
      peak_strength_MPa: {value: 80.43, std: 2.0}
      E_GPa: {value: 5.02, std: 0.3}
      poisson_ratio: {value: 0.20, std: 0.02}
  - name: ucs_45
    kind: ucs
    specimen: {width: 0.05, height: 100mm}
    flaw: {dip_angle_deg: 45, length: 15mm, width: 1mm}
    loading_rate: 0.05mm/s
    curve: ucs_45.csv
  - id: brazilian
    kind: brazilian
    specimen: {diameter_mm: 50, thickness_mm: 25}
    loading: {strain_rate_per_s: 1.0e-5}
    results: {tensile_strength_MPa: {value: 4.75, std: 0.3}}
)";

// The message of the error `text` gives, with its line ("line: message"), or "no error".
std::string error_of(const std::string& text) {
  try {
    parse_manifest(text, "m.yaml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().file, "m.yaml");
    return std::to_string(e.loc().line) + ": " + e.what();
  }
  return "no error";
}

std::string curve_error(const std::string& text) {
  try {
    parse_curve(text, "c.csv");
  } catch (const InputError& e) {
    return std::to_string(e.loc().line) + ": " + e.what();
  }
  return "no error";
}

TEST(Manifest, ReadsTestsInSI) {
  Manifest m = parse_manifest(kGood, "m.yaml");
  EXPECT_EQ(m.material, "red sandstone");
  ASSERT_EQ(m.tests.size(), 3u);
  const LabTest& a = m.tests[0];
  EXPECT_EQ(a.name, "ucs_intact");
  EXPECT_EQ(a.kind, "ucs");
  EXPECT_EQ(a.line, 4);
  EXPECT_DOUBLE_EQ(a.width, 0.05);
  EXPECT_DOUBLE_EQ(a.height, 0.1);
  EXPECT_DOUBLE_EQ(a.thickness, 0.05);
  EXPECT_FALSE(a.has_flaw);
  ASSERT_TRUE(a.strain_rate);
  EXPECT_DOUBLE_EQ(*a.strain_rate, 1e-5);
  EXPECT_DOUBLE_EQ(a.results.at("peak_strength_MPa").value, 80.43);
  EXPECT_DOUBLE_EQ(*a.results.at("E_GPa").std, 0.3);
  const LabTest& b = m.tests[1];
  EXPECT_TRUE(b.has_flaw);
  EXPECT_DOUBLE_EQ(b.dip_angle_deg, 45);
  EXPECT_DOUBLE_EQ(b.flaw_length, 0.015);
  EXPECT_DOUBLE_EQ(b.flaw_width, 0.001);
  ASSERT_TRUE(b.platen_speed);
  EXPECT_DOUBLE_EQ(*b.platen_speed, 0.05e-3);
  EXPECT_EQ(b.curve, "ucs_45.csv");
  const LabTest& c = m.tests[2];
  EXPECT_EQ(c.name, "brazilian");
  EXPECT_DOUBLE_EQ(c.diameter, 0.05);
  EXPECT_DOUBLE_EQ(c.thickness, 0.025);
  EXPECT_DOUBLE_EQ(*c.strain_rate, 1e-5);
  EXPECT_NO_THROW(validate_manifest(kGood));
}

TEST(Manifest, ErrorsNameTheLine) {
  EXPECT_EQ(error_of("tests: [\n"), "2: not valid YAML: end of sequence flow not found");
  EXPECT_EQ(error_of("- a\n- b\n"), "1: a measurement manifest is a map with a `tests:` list, not a list");
  EXPECT_EQ(error_of("material: x\n"), "1: missing `tests:` (the list of lab tests)");
  EXPECT_EQ(error_of("test:\n  - name: a\n"),
            "1: manifest: unknown key 'test' (known: material, source, note, description, tests); did you mean tests?");
  EXPECT_EQ(error_of("tests: []\n"), "1: tests must be a non-empty list (- name: ...), not a list");
  EXPECT_EQ(error_of("tests:\n  - kind: ucs\n"), "2: test #1: missing `name:`");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: triaxial\n"), "3: test 'a': kind must be ucs or brazilian, not 'triaxial'");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: ucs\n    specimen: {width: 50mm}\n"),
            "4: test 'a': a ucs specimen needs width (or diameter) and height");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: ucs\n    specimen: {width: 50parsec, height: 1}\n"),
            "4: test 'a' specimen width: '50parsec' is not a length (unknown length unit 'parsec' (allowed: km, cm, mm, "
            "um, nm, m))");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: ucs\n    specimen: {width: -50mm, height: 1}\n"),
            "4: test 'a' specimen width = -50mm must be positive");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: ucs\n    specimen: {width: .nan, height: 1}\n"),
            "4: test 'a' specimen width: '.nan' is not a length (expected a number)");
  EXPECT_EQ(error_of("tests:\n  - name: a\n    kind: ucs\n    specimen: {width: 50mm, height: 100mm, widht: 3}\n"),
            "4: test 'a' specimen: unknown key 'widht' (known: width, width_mm, width_m, height, height_mm, height_m, "
            "thickness, thickness_mm, thickness_m, diameter, diameter_mm, diameter_m); did you mean width?");
  const std::string ucs = "tests:\n  - name: a\n    kind: ucs\n    specimen: {width: 50mm, height: 100mm}\n";
  EXPECT_EQ(error_of(ucs), "2: test 'a': needs a curve or results (nothing to compare with)");
  EXPECT_EQ(error_of(ucs + "    results: {peak_strength_MPa: {std: 2}}\n"),
            "5: test 'a' result peak_strength_MPa has no value (write {value: X, std: Y})");
  EXPECT_EQ(error_of(ucs + "    results: {peak_strength_MPa: {value: 80, std: -2}}\n"),
            "5: test 'a' result peak_strength_MPa std = -2 must not be negative");
  EXPECT_EQ(error_of(ucs + "    results: {poisson_ratio: 0.7}\n"), "5: test 'a' result poisson_ratio = 0.7 must be in (-1, 0.5)");
  EXPECT_EQ(error_of(ucs + "    results: {peak_stress_MPa: 80}\n").substr(0, 62),
            "5: test 'a' results: unknown key 'peak_stress_MPa' (known: pea");
  EXPECT_EQ(error_of(ucs + "    results: {E_GPa: [5, 0.3]}\n"),
            "5: test 'a' result E_GPa must be a number or {value: X, std: Y}, not a list");
  EXPECT_EQ(error_of(ucs + "    flaw: {dip_angle_deg: 200, length: 15mm, width: 1mm}\n    curve: a.csv\n"),
            "5: test 'a' flaw dip_angle_deg = 200 must be between 0 and 180 degrees");
  EXPECT_EQ(error_of(ucs + "    flaw: {dip_angle_deg: 45, length: 150mm, width: 1mm}\n    curve: a.csv\n"),
            "5: test 'a' flaw: length 0.15 m does not fit in the specimen (0.1 m)");
  EXPECT_EQ(error_of(ucs + "    flaw: {dip_angle_deg: 45, length: 15mm}\n    curve: a.csv\n"),
            "5: test 'a' flaw: needs length and width");
  EXPECT_EQ(error_of(ucs + "    flaw: yes\n    curve: a.csv\n"),
            "5: test 'a': flaw must be none or {dip_angle_deg: A, length: L, width: W}, not 'yes'");
  EXPECT_EQ(error_of(ucs + "    loading_rate: -1e-5\n    curve: a.csv\n"),
            "5: test 'a' loading_rate = -1e-5 must be a positive strain rate (1/s)");
  EXPECT_EQ(error_of(ucs + "    loading_rate: fast\n    curve: a.csv\n"),
            "5: test 'a' loading_rate: 'fast' is not a velocity (expected a number)");
  EXPECT_EQ(error_of(ucs + "    curve: a.csv\n  - name: a\n    kind: brazilian\n    specimen: {diameter: 50mm}\n"
                           "    results: {tensile_strength_MPa: 4}\n"),
            "6: test name 'a' is used twice (names must be unique)");
  EXPECT_EQ(error_of("tests:\n  - name: b\n    kind: brazilian\n    specimen: {diameter: 50mm}\n    results: {E_GPa: 5}\n"),
            "2: test 'b': a brazilian test needs tensile_strength_MPa (or a curve)");
  EXPECT_EQ(error_of(ucs + "    curve: a.csv\n    curve: b.csv\n"),
            "6: test #1: key 'curve' given twice");
}

TEST(Manifest, RefusesBinaryAndDeepNesting) {
  EXPECT_EQ(error_of(std::string("tests:\n  - na\0me: a\n", 19)), "2: NUL byte in the manifest (is it a binary file?)");
  EXPECT_EQ(error_of("tests: " + std::string(100, '[')), "1: nested more than 64 levels deep");
  // Aliases are fine (yaml-cpp shares the nodes; nothing is expanded).
  EXPECT_EQ(error_of("tests:\n  - &t {name: a, kind: brazilian, specimen: {diameter: 50mm}, results: "
                     "{tensile_strength_MPa: 4}}\n  - *t\n"),
            "2: test name 'a' is used twice (names must be unique)");
}

TEST(Manifest, Curves) {
  MeasuredCurve c = parse_curve("# lab curve\naxial_strain, axial_stress_MPa, lateral_strain\n0,0,\n0.001,10,-0.0002\n");
  ASSERT_EQ(c.axial_strain.size(), 2u);
  EXPECT_DOUBLE_EQ(c.axial_stress[1], 10e6);
  EXPECT_TRUE(std::isnan(c.lateral_strain[0]));
  EXPECT_DOUBLE_EQ(c.lateral_strain[1], -0.0002);
  EXPECT_EQ(curve_error(""), "1: the curve file is empty (expected a header: axial_strain,axial_stress_MPa)");
  EXPECT_EQ(curve_error("strain,stress\n0,0\n1,1\n"),
            "1: the header has no column 'axial_strain' (columns: strain, stress)");
  EXPECT_EQ(curve_error("axial_strain,axial_stress_MPa\n0,0\n0.1,abc\n"), "3: axial_stress_MPa 'abc' is not a finite number");
  EXPECT_EQ(curve_error("axial_strain,axial_stress_MPa\n0,0\n0.1\n"), "3: 1 values on this row, the header has 2 columns");
  EXPECT_EQ(curve_error("axial_strain,axial_stress_MPa\n0,0\n"), "1: the curve has 1 data rows; at least 2 are needed");
  EXPECT_EQ(curve_error("axial_strain,axial_strain,axial_stress_MPa\n"), "1: column 'axial_strain' appears twice in the header");
}

TEST(Manifest, ReadManifestChecksCurveFiles) {
  auto dir = std::filesystem::temp_directory_path() / "cleave_manifest_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.yaml") << "tests:\n  - name: a\n    kind: ucs\n    specimen: {width: 50mm, height: 100mm}\n"
                                   "    curve: a.csv\n";
  try {
    read_manifest((dir / "m.yaml").string());
    ADD_FAILURE() << "no error for a missing curve file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_NE(std::string(e.what()).find("test 'a': cannot open curve file"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "a.csv") << "axial_strain,axial_stress_MPa\n0,0\n0.001,12\n";
  EXPECT_EQ(read_manifest((dir / "m.yaml").string()).tests.size(), 1u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cleave
