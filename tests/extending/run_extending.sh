#!/usr/bin/env bash
# An out-of-tree block, as a user builds it: installs this build to a temporary prefix,
# configures and builds examples/extending against it from a clean build directory, then
# runs its diagram through the library API (lag_demo) and through the installed `aidrive`
# with the plugin (the diagram's plugins: list, and --plugin). Removes everything it made.
#   run_extending.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/aidrive_extending.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
cmake -S "$src/examples/extending" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$tmp/configure.log" ||
  { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/build" -j2 > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }

# 1. The library API: lag_demo checks the lag's step response against its closed form.
"$tmp/build/lag_demo" "$tmp/build/lag.yaml"

# 2. The stock CLI loads liblag_blocks.so named by the diagram (relative to it), run from
#    another directory so that nothing resolves relative to the working directory.
(cd "$tmp" && "$prefix/bin/aidrive" run build/lag.yaml --out run -q --no-plot)
# The last row of the log: t = 3, u = 1, lag = 1 - exp(-(3 - 1) / 0.5).
tail -n 1 "$tmp/run/log.csv" | awk -F, '{
  e = 1 - exp(-(3 - 1) / 0.5); d = $3 - e; if (d < 0) d = -d;
  printf "aidrive run: lag.out at t = %s s: %.9f (closed form %.9f)\n", $1, $3, e;
  exit !($1 == 3 && d < 1e-6) }'

# 3. --plugin: the block type is listed with its doc; without the plugin it is unknown.
"$prefix/bin/aidrive" blocks --plugin "$tmp/build/liblag_blocks.so" first_order_lag |
  grep -q "First-order lag"
if "$prefix/bin/aidrive" blocks first_order_lag > /dev/null 2>&1; then
  echo "first_order_lag is known without its plugin" >&2
  exit 1
fi
# 4. The installed Python package (when the build has it: the test passes AIDRIVE_PYTHON and
#    the package's folder under the prefix) runs the same diagram, the plugin loaded into
#    the Python process (docs/python.md).
if [ -n "${AIDRIVE_PYTHON:-}" ]; then
  (cd "$tmp" && PYTHONPATH="$prefix/$AIDRIVE_PYTHON_DIR" "$AIDRIVE_PYTHON" -c '
import math, aidrive
assert aidrive.__file__.startswith("'"$prefix"'"), aidrive.__file__
log = aidrive.run("build/lag.yaml")
e = 1 - math.exp(-(3 - 1) / 0.5)
t, lag = log["t"][-1], log["lag.out[0]"][-1]
print(f"aidrive.run: lag.out at t = {t} s: {lag:.9f} (closed form {e:.9f})")
assert t == 3 and abs(lag - e) < 1e-6')
fi
echo "run_extending.sh: ok"
