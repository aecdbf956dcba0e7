#!/usr/bin/env bash
# The Python checks that follow the README's test command in CI (.ci/run),
# run after `cargo test --release` (which builds the extension and the
# binary, and leaves the package installed in target/venv):
#
# 1. the wheel: maturin packages the release build as an abi3 wheel under
#    target/wheels/; a fresh venv installs it (timed: it must take under
#    30 s) and runs the pytest suite against the installed wheel;
# 2. mypy --strict on the examples and the tests, against the package's
#    type stubs;
# 3. the documentation site (tools/docs.py: mkdocs --strict, the notebooks
#    executed, every command and public Python name present).
#
# Usage: tools/python-checks.sh   (from anywhere; needs target/venv, made by
# .ci/run or by the first `cargo test --release`)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/venv
bin=target/release/tiresweep
[ -x "$venv/bin/python" ] || { echo "tools/python-checks.sh: no $venv (cargo test --release makes it)" >&2; exit 1; }
[ -x "$bin" ] || { echo "tools/python-checks.sh: no $bin (cargo build --release)" >&2; exit 1; }

echo "== wheel"
rm -rf target/wheels
"$venv/bin/maturin" build --release --quiet -m python/Cargo.toml \
    -i "$venv/bin/python" -o target/wheels
wheel=$(ls target/wheels/tiresweep-*-abi3-*.whl)
echo "built $wheel ($(du -h "$wheel" | cut -f1))"
fresh=target/wheel-venv
rm -rf "$fresh"
python3 -m venv "$fresh"
t0=$(date +%s.%N)
"$fresh/bin/pip" install --quiet --disable-pip-version-check "$wheel"
t1=$(date +%s.%N)
install_s=$(python3 -c "print(f'{$t1 - $t0:.1f}')")
echo "a fresh venv installed the wheel (and numpy) in $install_s s"
python3 -c "import sys; sys.exit(0 if $t1 - $t0 < 30 else 1)" || {
    echo "tools/python-checks.sh: installing the wheel took $install_s s, over 30 s" >&2; exit 1; }
# What the tests import beside the package (no maturin, no docs tools).
grep -v -E '^(maturin|mkdocs|mkdocstrings|nbconvert|nbclient|ipykernel|mypy|pandas-stubs)' \
    tests/requirements.txt > target/wheel-test-requirements.txt
"$fresh/bin/pip" install --quiet --disable-pip-version-check -r target/wheel-test-requirements.txt
where=$("$fresh/bin/python" -c "import tiresweep, os; print(os.path.dirname(tiresweep.__file__))" )
case "$where" in
    "$PWD/$fresh"/*) echo "tests import the installed wheel: $where" ;;
    *) echo "tools/python-checks.sh: the tests would import $where, not the wheel" >&2; exit 1 ;;
esac
TIRESWEEP_BIN="$PWD/$bin" "$fresh/bin/python" -m pytest python/tests -q -rs -p no:cacheprovider

echo "== mypy --strict"
(cd python && "../$venv/bin/python" -m mypy --strict tests ../examples/python)

echo "== documentation site"
"$venv/bin/python" tools/docs.py --bin "$bin"
