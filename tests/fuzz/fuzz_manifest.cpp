// libFuzzer harness: the measurement manifest reader (src/study/manifest.hpp): the bytes are parsed
// as a manifest (YAML through yaml-cpp, then validated) and as a measured curve (CSV).
//
// Expected outcome: an InputError with the file, a line inside the text and a message. Findings: a
// crash or sanitizer report, any other exception (a yaml-cpp exception that escaped the validator),
// an error without a location or with a line past the end of the text.
#include <algorithm>

#include "fuzz_common.hpp"
#include "study/manifest.hpp"

namespace {

void check_location(const cleave::InputError& e, const std::string& text, const char* what) {
  (void)e.format();
  int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  if (!e.has_loc() || e.loc().file != "fuzz.yaml" || e.loc().line < 1 || e.loc().line > lines)
    fuzz::finding(what, std::string(e.what()) + " (line " + std::to_string(e.loc().line) + " of " +
                            std::to_string(lines) + ")");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > (1 << 16)) return 0;
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    cleave::Manifest m = cleave::parse_manifest(text, "fuzz.yaml");
    if (m.tests.empty()) fuzz::finding("a manifest without tests was accepted", text);
    for (const auto& t : m.tests)
      if (t.name.empty() || (t.kind != "ucs" && t.kind != "brazilian"))
        fuzz::finding("a test without a name or kind was accepted", text);
  } catch (const cleave::InputError& e) {
    check_location(e, text, "a manifest error without a valid location");
  } catch (const std::exception& e) {
    fuzz::finding("parse_manifest threw a non-InputError", e.what());
  }
  try {
    cleave::MeasuredCurve c = cleave::parse_curve(text, "fuzz.yaml");
    if (c.axial_strain.size() != c.axial_stress.size() || c.axial_strain.size() < 2)
      fuzz::finding("a curve with mismatched or too few columns was accepted", text);
  } catch (const cleave::InputError& e) {
    check_location(e, text, "a curve error without a valid location");
  } catch (const std::exception& e) {
    fuzz::finding("parse_curve threw a non-InputError", e.what());
  }
  return 0;
}
