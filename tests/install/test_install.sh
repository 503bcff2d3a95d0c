#!/usr/bin/env bash
# Installed cleave runs on its own: `cmake --install BUILD` to a temporary prefix, the prefix moved to a
# second place (so nothing can rely on the path it was installed to), then from an empty folder
#   - `cleave -h` names PREFIX/share/cleave as the data directory;
#   - a deck reads `read_params red_sandstone.yaml` from the installed potentials/;
#   - `cleave compare study.yaml -j 2` (one intact UCS test, a 10 mm x 20 mm specimen) exits 0, writes its
#     report, and none of its files names the source tree (parameter set, templates and tools all come
#     from the installed data directory).
# Usage: tests/install/test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
fail() { echo "FAIL install_compare: $*" >&2; exit 1; }

tmp=$(mktemp -d /tmp/cleave_install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/first" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
mv "$tmp/first" "$tmp/prefix"
prefix=$tmp/prefix
cleave=$prefix/bin/cleave
for f in bin/cleave share/cleave/potentials/red_sandstone.yaml share/cleave/potentials/effects \
         share/cleave/tools/cleave_study/__main__.py share/cleave/tools/cleave_study/templates/ucs.in \
         share/cleave/tools/cleave_post share/cleave/tools/cleave_plot.py share/cleave/tools/ucs_sweep.py; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done

# Nothing from the caller's environment may point the installed binary elsewhere.
unset CLEAVE_DATA_DIR CLEAVE_BINARY CLEAVE_STUDY_CACHE PYTHONPATH
work=$tmp/work
mkdir "$work"
cd "$work"

"$cleave" -h > help.txt
grep -qxF "Data directory (potentials/, tools/; \$CLEAVE_DATA_DIR overrides): $prefix/share/cleave" help.txt ||
  fail "cleave -h does not name $prefix/share/cleave: $(grep -i 'data directory' help.txt)"

printf 'read_params red_sandstone.yaml\nprint "pb_emod ${pb_emod}"\n' > in.params
"$cleave" -in in.params -log none > params.txt || { cat params.txt; fail "read_params from the installed potentials/"; }
grep -q "^pb_emod " params.txt || fail "read_params defined no pb_emod: $(cat params.txt)"

cat > measurements.yaml <<'YAML'
tests:
  - id: ucs
    kind: ucs
    specimen: {width_mm: 10, height_mm: 20}
    results: {peak_strength_MPa: {value: 80.0, std: 5.0}}
YAML
cat > study.yaml <<'YAML'
name: tiny
measurements: measurements.yaml
model:
  params: red_sandstone.yaml
  vars: {rmin: 0.0006, porosity: 0.21}
YAML
rc=0
"$cleave" compare study.yaml -j 2 --quiet > compare.txt 2>&1 || rc=$?
[ $rc -eq 0 ] || { cat compare.txt; fail "cleave compare exited $rc"; }
for f in report/report.yaml report/report.md; do
  [ -s "$f" ] || { cat compare.txt; fail "no $f"; }
done
grep -q "^error:" report/report.yaml || fail "report.yaml has no error: $(head -5 report/report.yaml)"
if grep -rlF "$src/" report > found.txt; then
  fail "the installed cleave used the source tree $src: $(head -3 found.txt | tr '\n' ' ')"
fi
grep -rqF "$prefix/share/cleave/potentials/red_sandstone.yaml" report/runs ||
  fail "the runs did not read the installed parameter set"
echo "PASS install_compare: installed to $prefix; cleave -h, read_params and cleave compare use $prefix/share/cleave"
