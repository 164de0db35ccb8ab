#!/usr/bin/env bash
# Build the hand-written lag.fmu (FMI 2.0 CS, linux64) used to smoke-test the
# Python importers. Needs gcc and the FMI headers that fmpy ships.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
out="${1:-$root/out/lag.fmu}"
py="$root/.venv/bin/python"
inc="$("$py" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/binaries/linux64" "$(dirname "$out")"
gcc -shared -fPIC -O2 -Wall -Wextra -fvisibility=default -I"$inc" "$here/lag.c" -o "$tmp/binaries/linux64/lag.so"
cp "$here/modelDescription.xml" "$tmp/"
rm -f "$out"
"$py" - "$tmp" "$out" <<'PY'
import os, sys, zipfile
src, out = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
    for d, _, fs in os.walk(src):
        for f in fs:
            p = os.path.join(d, f)
            z.write(p, os.path.relpath(p, src))
PY
echo "$out"
