#!/usr/bin/env bash
# Installs Dany with its test extras into ./.venv and runs every test: Rust (cargo
# test on the workspace) and Python (pytest). Run from anywhere: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# The C export's cross-checks build for a Cortex-M4F and a Cortex-M3 and run on qemu's MPS2
# boards: Debian's Arm cross compiler and emulator, installed here when missing (as root).
if ! command -v arm-none-eabi-gcc >/dev/null || ! command -v qemu-system-arm >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
            gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm >/dev/null
    else
        echo "note: gcc-arm-none-eabi and qemu-system-arm are missing and cannot be installed" \
            "(not root): the emulated Cortex-M tests will be skipped" >&2
    fi
fi
if command -v arm-none-eabi-gcc >/dev/null && command -v qemu-system-arm >/dev/null; then
    export DANY_REQUIRE_ARM=1 # installed: the Cortex-M tests run, not skip
fi

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test,mujoco,sweep]"

cargo test --workspace --exclude dany-py
cargo test -p dany-core --no-default-features --lib
# The MuJoCo cross-checks run, not skip: the mujoco extra is installed above.
DANY_REQUIRE_MUJOCO=1 .venv/bin/python -m pytest -q
