#!/usr/bin/env bash
# ir-sim's step next to hybridnav's closed-loop step on the same scenes, in one run.
# Installs ir-sim (pinned) in a virtual environment under target/, builds hybridnav in
# release, and prints compare.py's JSON. Arguments go to compare.py (--seeds, --repeats, ...).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="${IRSIM_VENV:-$root/target/irsim-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet 'ir-sim==2.12.0'
cargo build --release --quiet --manifest-path "$root/Cargo.toml"
MPLBACKEND=Agg "$venv/bin/python" "$root/benches/irsim/compare.py" --hybridnav "$root/target/release/hybridnav" "$@"
