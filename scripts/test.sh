#!/usr/bin/env bash
# The project's test command: every unit, property and integration test, including the ones
# that race with the real irace (R package), the replay viewer's in headless Chromium, and the
# job array submitted to a real Slurm.
# Installs R and irace, Chromium, and Slurm with munge first when they are missing
# (Debian/Ubuntu: `apt-get install r-cran-irace chromium slurm-wlm munge`; needs root or sudo),
# then starts a one-node Slurm on this machine for the tests (scripts/slurm-local.sh) and stops
# it when they end.
set -euo pipefail
cd "$(dirname "$0")/.."

sudo_if_needed=()
if [ "$(id -u)" -ne 0 ]; then sudo_if_needed=(sudo); fi

missing=()
if ! Rscript -e 'library(irace)' >/dev/null 2>&1; then missing+=(r-cran-irace); fi
if ! command -v "${CHROMIUM:-chromium}" >/dev/null 2>&1; then missing+=(chromium); fi
if ! command -v slurmctld >/dev/null 2>&1 || ! command -v sbatch >/dev/null 2>&1; then missing+=(slurm-wlm); fi
if ! command -v munged >/dev/null 2>&1; then missing+=(munge); fi
if [ "${#missing[@]}" -gt 0 ]; then
    echo "missing: installing ${missing[*]} with apt-get" >&2
    "${sudo_if_needed[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_if_needed[@]}" apt-get install -y -qq "${missing[@]}"
fi

slurm_dir=$(mktemp -d "${TMPDIR:-/tmp}/swarm-hh-slurm.XXXXXX")
stop_slurm() { "${sudo_if_needed[@]}" ./scripts/slurm-local.sh stop "$slurm_dir" || true; }
trap stop_slurm EXIT
"${sudo_if_needed[@]}" ./scripts/slurm-local.sh start "$slurm_dir" >/dev/null
export SLURM_CONF=$slurm_dir/slurm.conf

cargo test --workspace -- --include-ignored
