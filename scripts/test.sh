#!/usr/bin/env bash
# Installs Dany with its test extras into ./.venv and runs every test: Rust (cargo
# test on the workspace) and Python (pytest). Run from anywhere: bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# What pip cannot give, from Debian, installed here when missing (as root): the Arm cross
# compiler and emulator of the C export's tests (a Cortex-M4F and a Cortex-M3 on qemu's MPS2
# boards), and the headless browser of the designer page's test.
need=()
command -v arm-none-eabi-gcc >/dev/null || need+=(gcc-arm-none-eabi libnewlib-arm-none-eabi)
command -v qemu-system-arm >/dev/null || need+=(qemu-system-arm)
command -v chromium >/dev/null || need+=(chromium)
command -v chromedriver >/dev/null || need+=(chromium-driver)
if [ "${#need[@]}" -gt 0 ]; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
    else
        echo "note: ${need[*]} missing and cannot be installed (not root): their tests will be skipped" >&2
    fi
fi
# Installed: those tests run, not skip.
if command -v arm-none-eabi-gcc >/dev/null && command -v qemu-system-arm >/dev/null; then
    export DANY_REQUIRE_ARM=1
fi
if command -v chromium >/dev/null && command -v chromedriver >/dev/null; then
    export DANY_REQUIRE_BROWSER=1
fi

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test,mujoco,sweep,design,docs]"

cargo test --workspace --exclude dany-py
# The physics step's allocation tests need rapier without its debug-only invariant checks
# (which allocate): the release build.
cargo test --release -p dany-sim --test sim_alloc
cargo test -p dany-core --no-default-features --lib
# The MuJoCo cross-checks run, not skip: the mujoco extra is installed above.
DANY_REQUIRE_MUJOCO=1 .venv/bin/python -m pytest -q
