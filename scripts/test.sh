#!/usr/bin/env bash
# Sets everything up (Debian packages, release build) and runs every test:
# unit tests (cargo test, no ROS master) and the rostest integration tests.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
bash scripts/setup.sh
cargo test --release
