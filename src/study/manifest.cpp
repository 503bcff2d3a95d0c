#include "study/manifest.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/args.hpp"
#include "core/units.hpp"

namespace cleave {

namespace {

constexpr size_t kMaxText = 16u << 20;  // 16 MiB: a manifest is a few kB, a curve a few MB
constexpr int kMaxFlowDepth = 64;       // [ and { nesting; yaml-cpp recurses once per level
constexpr size_t kMaxTests = 100000;

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t nl = text.find('\n', start);
    size_t end = nl == std::string::npos ? text.size() : nl;
    std::string l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.pop_back();
    out.push_back(std::move(l));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return out;
}

// Errors located in one text: "ERROR: file:line: message" with the line and a caret.
class Located {
 public:
  Located(const std::string& text, std::string file) : file_(std::move(file)), lines_(split_lines(text)) {}
  [[noreturn]] void fail_line(int line, int col, int len, const std::string& msg) const {
    SourceLoc loc;
    loc.file = file_;
    loc.line = line > 0 ? line : 1;
    if (loc.line <= static_cast<int>(lines_.size())) loc.text = lines_[loc.line - 1];
    if (col >= static_cast<int>(loc.text.size())) col = -1;
    throw InputError(loc, msg, col, len);
  }
  [[noreturn]] void fail(const YAML::Mark& m, const std::string& msg, int len = 1) const {
    fail_line(m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column : -1, len, msg);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const {
    int len = n.IsScalar() ? static_cast<int>(std::max<size_t>(1, n.Scalar().size())) : 1;
    fail(n.Mark(), msg, len);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> lines_;
};

void check_bytes(const Located& L, const std::string& text, const char* what) {
  if (text.size() > kMaxText)
    L.fail_line(1, -1, 0, fmt::format("the {} is {} bytes long; at most {} are read", what, text.size(), kMaxText));
  int line = 1, col = 0;
  for (char c : text) {
    if (c == '\0') L.fail_line(line, col, 1, fmt::format("NUL byte in the {} (is it a binary file?)", what));
    if (c == '\n') { ++line; col = 0; } else ++col;
  }
}

// yaml-cpp parses [ and { recursively: refuse absurd nesting before it does (quotes and comments
// are skipped roughly; a manifest never nests more than three levels).
void check_flow_depth(const Located& L, const std::string& text) {
  int depth = 0, line = 1, col = 0;
  char quote = 0;
  bool comment = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\n') { ++line; col = 0; comment = false; if (quote == '\'') quote = 0; continue; }
    ++col;
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
      else if (quote == '"' && c == '\\') ++i, ++col;
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t')) comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth)
        L.fail_line(line, col - 1, 1, fmt::format("nested more than {} levels deep", kMaxFlowDepth));
    } else if ((c == ']' || c == '}') && depth > 0) --depth;
  }
}

std::string node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return fmt::format("'{}'", n.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

// The keys of a map, each once, all known (a typo gets a did-you-mean).
std::map<std::string, YAML::Node> keys_of(const Located& L, const YAML::Node& map, const std::string& where,
                                          const std::vector<std::string>& known) {
  std::map<std::string, YAML::Node> out;
  for (const auto& kv : map) {  // (by value: iterator-> would hand out a temporary proxy)
    const YAML::Node& k = kv.first;
    if (!k.IsScalar()) L.fail(k, fmt::format("{}: keys must be names, not {}", where, node_kind(k)));
    const std::string& key = k.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end())
      L.fail(k, fmt::format("{}: unknown key '{}' (known: {}){}", where, key, fmt::join(known, ", "),
                            did_you_mean(key, known)));
    if (!out.emplace(key, kv.second).second) L.fail(k, fmt::format("{}: key '{}' given twice", where, key));
  }
  return out;
}

std::string scalar(const Located& L, const YAML::Node& n, const std::string& what) {
  if (!n.IsScalar()) L.fail(n, fmt::format("{} must be a single value, not {}", what, node_kind(n)));
  return n.Scalar();
}

double number(const Located& L, const YAML::Node& n, const std::string& what, Quantity q = Quantity::None,
              double factor = 1.0) {
  std::string s = scalar(L, n, what);
  std::string why;
  auto v = parse_quantity(s, q, &why);
  if (!v)
    L.fail(n, fmt::format("{}: '{}' is not a {} ({})", what, s, q == Quantity::None ? "number" : quantity_name(q),
                          why));
  double x = *v * factor;
  if (!std::isfinite(x)) L.fail(n, fmt::format("{} = {} must be a finite number", what, s));
  return x;
}

double positive(const Located& L, const YAML::Node& n, const std::string& what, Quantity q = Quantity::None,
                double factor = 1.0) {
  double x = number(L, n, what, q, factor);
  if (!(x > 0)) L.fail(n, fmt::format("{} = {} must be positive", what, n.Scalar()));
  return x;
}

// A length given as KEY (unit suffix allowed, bare number = m), KEY_mm or KEY_m. 0 when absent.
double length(const Located& L, std::map<std::string, YAML::Node>& m, const std::string& key,
              const std::string& where) {
  int given = 0;
  double v = 0;
  for (auto [suffix, factor] : {std::pair<const char*, double>{"", 1.0}, {"_mm", 1e-3}, {"_m", 1.0}}) {
    auto it = m.find(key + suffix);
    if (it == m.end()) continue;
    if (++given > 1) L.fail(it->second, fmt::format("{}: give {} once (as {}, {}_mm or {}_m)", where, key, key, key, key));
    Quantity q = *suffix ? Quantity::None : Quantity::Length;
    v = positive(L, it->second, where + " " + key + suffix, q, factor);
  }
  return v;
}

const std::vector<std::string>& result_names() {
  // The four the engine's observables compare directly, and the rest of tools/cleave_study's list.
  static const std::vector<std::string> names = {
      "peak_strength_MPa", "E_GPa", "tensile_strength_MPa", "poisson_ratio", "ucs_MPa", "youngs_modulus_GPa",
      "peak_strain", "peak_strain_percent", "cc_ratio", "ci_ratio", "cd_ratio", "sigma_cc_MPa", "sigma_ci_MPa",
      "sigma_cd_MPa", "post_peak_drop"};
  return names;
}

MeasuredValue measured(const Located& L, const std::string& name, const YAML::Node& n, const std::string& where) {
  MeasuredValue r;
  r.line = n.Mark().line + 1;
  const std::string what = where + " result " + name;
  // (A pointer, not YAML::Node assignment: assigning one Node to another writes into the tree.)
  std::map<std::string, YAML::Node> m;
  const YAML::Node* vp = &n;
  if (n.IsMap()) {
    m = keys_of(L, n, what, {"value", "std", "method", "note"});
    if (!m.count("value")) L.fail(n, fmt::format("{} has no value (write {{value: X, std: Y}})", what));
    vp = &m["value"];
    if (m.count("std")) {
      r.std = number(L, m["std"], what + " std");
      if (*r.std < 0) L.fail(m["std"], fmt::format("{} std = {} must not be negative", what, m["std"].Scalar()));
    }
    if (m.count("method")) {
      static const std::vector<std::string> methods = {"tangent", "t50", "secant", "s50", "peak_secant", "sc"};
      if (name != "E_GPa" && name != "youngs_modulus_GPa")
        L.fail(m["method"], fmt::format("{}: only E_GPa takes a method", what));
      r.method = scalar(L, m["method"], what + " method");
      if (std::find(methods.begin(), methods.end(), r.method) == methods.end())
        L.fail(m["method"], fmt::format("{} method must be one of {}, not '{}'", what, fmt::join(methods, ", "), r.method));
    }
  } else if (!n.IsScalar()) {
    L.fail(n, fmt::format("{} must be a number or {{value: X, std: Y}}, not {}", what, node_kind(n)));
  }
  const YAML::Node& vnode = *vp;
  r.value = number(L, vnode, what);
  bool ratio = name == "poisson_ratio";
  if (ratio && !(r.value > -1 && r.value < 0.5))
    L.fail(vnode, fmt::format("{} = {} must be in (-1, 0.5)", what, vnode.Scalar()));
  if (!ratio && name != "post_peak_drop" && !(r.value > 0))
    L.fail(vnode, fmt::format("{} = {} must be positive", what, vnode.Scalar()));
  return r;
}

LabTest lab_test(const Located& L, const YAML::Node& t, size_t index) {
  LabTest lt;
  lt.line = t.Mark().line + 1;
  std::string where = fmt::format("test #{}", index + 1);
  if (!t.IsMap()) L.fail(t, fmt::format("{} must be a map (name, kind, specimen, ...), not {}", where, node_kind(t)));
  auto m = keys_of(L, t, where,
                   {"name", "id", "kind", "specimen", "flaw", "loading_rate", "loading", "curve", "results", "note", "vars"});
  if (m.count("name") && m.count("id")) L.fail(m["id"], where + ": give either name or id, not both");
  if (m.count("name") || m.count("id")) {
    const YAML::Node& n = m.count("name") ? m["name"] : m["id"];
    lt.name = scalar(L, n, where + " name");
    if (lt.name.empty()) L.fail(n, where + ": the name is empty");
  } else {
    L.fail(t, where + ": missing `name:`");
  }
  where = fmt::format("test '{}'", lt.name);
  if (!m.count("kind")) L.fail(t, where + ": missing `kind:` (ucs or brazilian)");
  lt.kind = scalar(L, m["kind"], where + " kind");
  if (lt.kind != "ucs" && lt.kind != "brazilian")
    L.fail(m["kind"], fmt::format("{}: kind must be ucs or brazilian, not '{}'{}", where, lt.kind,
                                  did_you_mean(lt.kind, {"ucs", "brazilian"})));

  if (!m.count("specimen")) L.fail(t, where + ": missing `specimen:`");
  const YAML::Node& sp = m["specimen"];
  if (!sp.IsMap()) L.fail(sp, fmt::format("{}: specimen must be a map such as {{width: 50mm, height: 100mm}}, not {}",
                                          where, node_kind(sp)));
  std::vector<std::string> spk;
  for (const char* k : {"width", "height", "thickness", "diameter"})
    for (const char* s : {"", "_mm", "_m"}) spk.push_back(std::string(k) + s);
  auto sm = keys_of(L, sp, where + " specimen", spk);
  lt.width = length(L, sm, "width", where + " specimen");
  lt.height = length(L, sm, "height", where + " specimen");
  lt.thickness = length(L, sm, "thickness", where + " specimen");
  lt.diameter = length(L, sm, "diameter", where + " specimen");
  if (lt.kind == "ucs") {
    if (lt.width == 0 && lt.diameter > 0) lt.width = lt.diameter;
    if (lt.width == 0 || lt.height == 0) L.fail(sp, where + ": a ucs specimen needs width (or diameter) and height");
  } else if (lt.diameter == 0) {
    if (lt.width == 0) L.fail(sp, where + ": a brazilian specimen needs a diameter");
    lt.diameter = lt.width;
  }

  if (m.count("flaw")) {
    const YAML::Node& fl = m["flaw"];
    if (fl.IsScalar() || fl.IsNull()) {
      std::string s = fl.IsNull() ? "none" : fl.Scalar();
      if (s != "none" && s != "intact" && s != "false")
        L.fail(fl, fmt::format("{}: flaw must be none or {{dip_angle_deg: A, length: L, width: W}}, not '{}'", where, s));
    } else if (fl.IsMap()) {
      std::vector<std::string> fk = {"dip_angle_deg", "angle_deg", "angle", "mode"};
      for (const char* k : {"length", "width"})
        for (const char* s : {"", "_mm", "_m"}) fk.push_back(std::string(k) + s);
      auto fm = keys_of(L, fl, where + " flaw", fk);
      int angles = 0;
      for (const char* k : {"dip_angle_deg", "angle_deg", "angle"}) {
        if (!fm.count(k)) continue;
        if (++angles > 1) L.fail(fm[k], where + " flaw: give the dip angle once (dip_angle_deg)");
        lt.dip_angle_deg = number(L, fm[k], where + " flaw " + k, Quantity::Angle);
        if (!(lt.dip_angle_deg >= 0 && lt.dip_angle_deg <= 180))
          L.fail(fm[k], fmt::format("{} flaw {} = {} must be between 0 and 180 degrees", where, k, fm[k].Scalar()));
      }
      if (!angles) L.fail(fl, where + " flaw: missing dip_angle_deg");
      lt.flaw_length = length(L, fm, "length", where + " flaw");
      lt.flaw_width = length(L, fm, "width", where + " flaw");
      if (lt.flaw_length == 0 || lt.flaw_width == 0) L.fail(fl, where + " flaw: needs length and width");
      if (lt.flaw_width > lt.flaw_length)
        L.fail(fl, fmt::format("{} flaw: width {:g} m is larger than its length {:g} m", where, lt.flaw_width,
                               lt.flaw_length));
      double size = lt.kind == "ucs" ? std::max(lt.width, lt.height) : lt.diameter;
      if (lt.flaw_length >= size)
        L.fail(fl, fmt::format("{} flaw: length {:g} m does not fit in the specimen ({:g} m)", where, lt.flaw_length,
                               size));
      if (fm.count("mode")) {
        std::string mode = scalar(L, fm["mode"], where + " flaw mode");
        if (mode != "open" && mode != "filled")
          L.fail(fm["mode"], fmt::format("{} flaw mode must be open or filled, not '{}'", where, mode));
      }
      lt.has_flaw = true;
    } else {
      L.fail(fl, fmt::format("{}: flaw must be none or a map, not {}", where, node_kind(fl)));
    }
  }

  if (m.count("loading_rate") && m.count("loading"))
    L.fail(m["loading"], where + ": give loading_rate or loading, not both");
  if (m.count("loading_rate")) {
    const YAML::Node& n = m["loading_rate"];
    std::string s = scalar(L, n, where + " loading_rate");
    if (s.size() > 2 && s.compare(s.size() - 2, 2, "/s") == 0 && !parse_quantity(s, Quantity::Velocity)) {
      auto v = parse_double(s.substr(0, s.size() - 2));
      if (!v || !std::isfinite(*v) || !(*v > 0))
        L.fail(n, fmt::format("{} loading_rate: '{}' is not a positive strain rate (1/s)", where, s));
      lt.strain_rate = *v;
    } else if (auto v = parse_double(s)) {
      if (!std::isfinite(*v) || !(*v > 0))
        L.fail(n, fmt::format("{} loading_rate = {} must be a positive strain rate (1/s)", where, s));
      lt.strain_rate = *v;
    } else {
      lt.platen_speed = positive(L, n, where + " loading_rate", Quantity::Velocity);
    }
  } else if (m.count("loading")) {
    const YAML::Node& ld = m["loading"];
    if (!ld.IsMap()) L.fail(ld, fmt::format("{}: loading must be a map, not {}", where, node_kind(ld)));
    auto lm = keys_of(L, ld, where + " loading", {"strain_rate_per_s", "strain_rate", "platen_speed_m_s", "note", "text"});
    for (const char* k : {"strain_rate_per_s", "strain_rate"})
      if (lm.count(k)) lt.strain_rate = positive(L, lm[k], where + " loading " + k);
    if (lm.count("platen_speed_m_s")) lt.platen_speed = positive(L, lm["platen_speed_m_s"], where + " loading platen_speed_m_s");
  }

  if (m.count("curve")) {
    const YAML::Node& c = m["curve"];
    if (c.IsMap()) {
      auto cm = keys_of(L, c, where + " curve", {"file"});
      if (!cm.count("file")) L.fail(c, where + " curve: missing file");
      lt.curve = scalar(L, cm["file"], where + " curve file");
    } else {
      lt.curve = scalar(L, c, where + " curve");
    }
    if (lt.curve.empty()) L.fail(c, where + ": the curve file name is empty");
  }

  if (m.count("results")) {
    const YAML::Node& r = m["results"];
    if (!r.IsMap() && !r.IsNull())
      L.fail(r, fmt::format("{}: results must be a map of name: {{value: X, std: Y}}, not {}", where, node_kind(r)));
    if (r.IsMap()) {
      auto rm = keys_of(L, r, where + " results", result_names());
      for (auto& [name, node] : rm) lt.results[name] = measured(L, name, node, where);
      for (const char* stage : {"sigma_cc_MPa", "sigma_ci_MPa", "sigma_cd_MPa"})
        if (rm.count(stage) && !rm.count("peak_strength_MPa") && !rm.count("ucs_MPa"))
          L.fail(rm[stage], fmt::format("{}: {} needs peak_strength_MPa in the same results", where, stage));
    }
  }
  if (lt.curve.empty() && lt.results.empty()) L.fail(t, where + ": needs a curve or results (nothing to compare with)");
  if (lt.kind == "brazilian" && lt.curve.empty() && !lt.results.count("tensile_strength_MPa"))
    L.fail(t, where + ": a brazilian test needs tensile_strength_MPa (or a curve)");
  return lt;
}

std::string slurp(const std::string& path, const char* what) {
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw InputError(fmt::format("cannot open {} '{}': {}", what, path, std::strerror(errno)));
  std::string data;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, fp)) > 0) {
    data.append(buf, n);
    if (data.size() > kMaxText) break;
  }
  bool bad = std::ferror(fp);
  int err = errno;
  std::fclose(fp);
  if (bad) throw InputError(fmt::format("cannot read {} '{}': {}", what, path, std::strerror(err)));
  return data;
}

}  // namespace

Manifest parse_manifest(const std::string& text, const std::string& file) {
  Located L(text, file);
  check_bytes(L, text, "manifest");
  check_flow_depth(L, text);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    L.fail(e.mark, fmt::format("not valid YAML: {}", e.msg));
  }
  Manifest man;
  man.file = file;
  if (!root.IsMap())
    L.fail_line(1, -1, 0, fmt::format("a measurement manifest is a map with a `tests:` list, not {}", node_kind(root)));
  // Everything below reads the tree only through checked accessors; yaml-cpp's own conversions
  // (as<double>() and friends) are never called, so a wrong type is our message, not its exception.
  try {
    auto m = keys_of(L, root, "manifest", {"material", "source", "note", "description", "tests"});
    if (m.count("material")) man.material = scalar(L, m["material"], "material");
    if (m.count("source")) man.source = scalar(L, m["source"], "source");
    if (!m.count("tests")) L.fail_line(1, -1, 0, "missing `tests:` (the list of lab tests)");
    const YAML::Node& tests = m["tests"];
    if (!tests.IsSequence() || tests.size() == 0)
      L.fail(tests, fmt::format("tests must be a non-empty list (- name: ...), not {}", node_kind(tests)));
    if (tests.size() > kMaxTests) L.fail(tests, fmt::format("more than {} tests", kMaxTests));
    std::set<std::string> names;
    size_t k = 0;
    for (const auto& entry : tests) {
      LabTest t = lab_test(L, entry, k++);
      if (!names.insert(t.name).second)
        L.fail_line(t.line, -1, 0, fmt::format("test name '{}' is used twice (names must be unique)", t.name));
      man.tests.push_back(std::move(t));
    }
  } catch (const YAML::Exception& e) {
    L.fail(e.mark, fmt::format("unexpected YAML structure: {}", e.msg));
  }
  return man;
}

void validate_manifest(const std::string& text) { (void)parse_manifest(text); }

Manifest read_manifest(const std::string& path) {
  Manifest man = parse_manifest(slurp(path, "manifest"), path);
  std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::string text;
  for (const LabTest& t : man.tests) {
    if (t.curve.empty()) continue;
    std::filesystem::path c(t.curve);
    if (c.is_relative()) c = base / c;
    try {
      read_curve(c.string());
    } catch (InputError& e) {
      if (!e.has_loc()) {
        if (text.empty()) text = slurp(path, "manifest");
        Located L(text, path);
        L.fail_line(t.line, -1, 0, fmt::format("test '{}': {}", t.name, e.what()));
      }
      throw;
    }
  }
  return man;
}

MeasuredCurve parse_curve(const std::string& text, const std::string& file) {
  Located L(text, file);
  check_bytes(L, text, "curve file");
  std::vector<std::string> lines = split_lines(text);
  auto fields = [](const std::string& s) {
    std::vector<std::pair<std::string, int>> out;  // (trimmed text, column)
    size_t start = 0;
    for (;;) {
      size_t comma = s.find(',', start);
      size_t end = comma == std::string::npos ? s.size() : comma;
      size_t a = start, b = end;
      while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
      while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
      out.emplace_back(s.substr(a, b - a), static_cast<int>(a));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return out;
  };
  auto blank = [](const std::string& s) {
    size_t p = s.find_first_not_of(" \t");
    return p == std::string::npos || s[p] == '#';
  };
  size_t i = 0;
  while (i < lines.size() && blank(lines[i])) ++i;
  if (i >= lines.size()) L.fail_line(1, -1, 0, "the curve file is empty (expected a header: axial_strain,axial_stress_MPa)");
  auto head = fields(lines[i]);
  int header_line = static_cast<int>(i) + 1;
  int c_strain = -1, c_stress = -1, c_lateral = -1;
  std::set<std::string> seen;
  for (size_t k = 0; k < head.size(); ++k) {
    const auto& [name, col] = head[k];
    if (name.empty()) L.fail_line(header_line, col, 1, fmt::format("column {} of the header has no name", k + 1));
    if (!seen.insert(name).second) L.fail_line(header_line, col, static_cast<int>(name.size()),
                                               fmt::format("column '{}' appears twice in the header", name));
    if (name == "axial_strain") c_strain = static_cast<int>(k);
    else if (name == "axial_stress_MPa") c_stress = static_cast<int>(k);
    else if (name == "lateral_strain") c_lateral = static_cast<int>(k);
  }
  std::vector<std::string> names;
  for (auto& h : head) names.push_back(h.first);
  for (auto [need, idx] : {std::pair<const char*, int>{"axial_strain", c_strain}, {"axial_stress_MPa", c_stress}})
    if (idx < 0)
      L.fail_line(header_line, -1, 0, fmt::format("the header has no column '{}' (columns: {})", need,
                                                  fmt::join(names, ", ")));
  MeasuredCurve cv;
  for (++i; i < lines.size(); ++i) {
    if (blank(lines[i])) continue;
    int ln = static_cast<int>(i) + 1;
    auto f = fields(lines[i]);
    if (f.size() != head.size())
      L.fail_line(ln, -1, 0, fmt::format("{} values on this row, the header has {} columns", f.size(), head.size()));
    auto value = [&](int k, bool required) {
      const auto& [s, col] = f[static_cast<size_t>(k)];
      if (!required && (s.empty() || s == "nan" || s == "NaN")) return std::nan("");
      auto v = parse_double(s);
      if (!v || !std::isfinite(*v))
        L.fail_line(ln, col, static_cast<int>(std::max<size_t>(1, s.size())),
                    fmt::format("{} '{}' is not a finite number", names[static_cast<size_t>(k)], s));
      return *v;
    };
    cv.axial_strain.push_back(value(c_strain, true));
    cv.axial_stress.push_back(value(c_stress, true) * 1e6);
    if (c_lateral >= 0) cv.lateral_strain.push_back(value(c_lateral, false));
  }
  if (cv.axial_strain.size() < 2)
    L.fail_line(header_line, -1, 0, fmt::format("the curve has {} data rows; at least 2 are needed", cv.axial_strain.size()));
  return cv;
}

MeasuredCurve read_curve(const std::string& path) { return parse_curve(slurp(path, "curve file"), path); }

}  // namespace cleave
