#!/usr/bin/env bash
# The project's test command: every unit, property and integration test, including the ones
# that race with the real irace (R package) and the replay viewer's in headless Chromium.
# Installs R and irace, and Chromium, first when they are missing (Debian/Ubuntu:
# `apt-get install r-cran-irace chromium`; needs root or sudo).
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
if ! Rscript -e 'library(irace)' >/dev/null 2>&1; then missing+=(r-cran-irace); fi
if ! command -v "${CHROMIUM:-chromium}" >/dev/null 2>&1; then missing+=(chromium); fi
if [ "${#missing[@]}" -gt 0 ]; then
    echo "missing: installing ${missing[*]} with apt-get" >&2
    sudo_if_needed=()
    if [ "$(id -u)" -ne 0 ]; then sudo_if_needed=(sudo); fi
    "${sudo_if_needed[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_if_needed[@]}" apt-get install -y -qq "${missing[@]}"
fi

cargo test --workspace -- --include-ignored
