#!/usr/bin/env bash
# The project's test command: every unit, property and integration test, including the ones
# that race with the real irace (R package). Installs R and irace first when they are missing
# (Debian/Ubuntu: `apt-get install r-cran-irace`; needs root or sudo).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! Rscript -e 'library(irace)' >/dev/null 2>&1; then
    echo "R or irace missing: installing r-cran-irace with apt-get" >&2
    sudo_if_needed=()
    if [ "$(id -u)" -ne 0 ]; then sudo_if_needed=(sudo); fi
    "${sudo_if_needed[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_if_needed[@]}" apt-get install -y -qq r-cran-irace
fi

cargo test --workspace -- --include-ignored
