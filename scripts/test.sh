#!/usr/bin/env bash
# Installs Dany with its test extras into ./.venv and runs every test: Rust (cargo
# test on the workspace) and Python (pytest). Run from anywhere: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test,mujoco]"

cargo test --workspace --exclude dany-py
cargo test -p dany-core --no-default-features --lib
# The MuJoCo cross-checks run, not skip: the mujoco extra is installed above.
DANY_REQUIRE_MUJOCO=1 .venv/bin/python -m pytest -q
