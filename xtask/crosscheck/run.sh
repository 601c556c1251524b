#!/usr/bin/env bash
# Independent direct-collocation cross-check of the report's 41 exo-atmospheric cases (§11).
#
# Creates (once) a Python venv with casadi 3.8.2 (IPOPT 3.14.19 + MUMPS) and numpy, solves all
# 41 cases with exo_collocation.py, and writes docs/vv/exo-crosscheck.json and
# docs/vv/exo-crosscheck.md. Not part of default CI; run on demand from anywhere:
#
#   xtask/crosscheck/run.sh
#
# Environment:
#   CROSSCHECK_VENV    venv location (default: <repo>/target/crosscheck-venv)
#   CROSSCHECK_PYTHON  interpreter used to create the venv (default: python3, needs >= 3.9)
#   CROSSCHECK_MESH_CHECK  cases re-solved on the doubled mesh (default below)
set -euo pipefail
export PYTHONDONTWRITEBYTECODE=1  # keep __pycache__ out of the source tree

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${CROSSCHECK_VENV:-$root/target/crosscheck-venv}"
python="${CROSSCHECK_PYTHON:-python3}"
mesh_check="${CROSSCHECK_MESH_CHECK:-1,3,14,19,25,33,39}"
work="$root/target/crosscheck"

if ! "$venv/bin/python" -c 'import casadi, numpy; assert casadi.__version__ == "3.8.2"' 2>/dev/null; then
    echo "creating venv $venv" >&2
    "$python" -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check "casadi==3.8.2" numpy
fi

mkdir -p "$work" "$root/docs/vv"
start=$(date +%s)
cd "$here"
"$venv/bin/python" exo_collocation.py --all --mesh-check "$mesh_check" --out "$work/raw.json" \
    | tee "$work/log.txt"
end=$(date +%s)
"$venv/bin/python" report.py "$work/raw.json" "$root/docs/vv/exo-crosscheck.json" \
    "$root/docs/vv/exo-crosscheck.md" --runtime-s "$((end - start))"
echo "wrote docs/vv/exo-crosscheck.json and docs/vv/exo-crosscheck.md ($((end - start)) s)" >&2
