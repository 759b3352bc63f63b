#!/usr/bin/env bash
# Measures the replay viewer on a 50-iteration, 10-robot run (the issue's targets): the page's
# size, its time to first frame in headless Chromium, and its frame rate playing at 1×.
#   scripts/measure-viewer.sh [OUT_DIR] [LAYOUT]
# (SWARM_HH=path/to/swarm-hh uses that binary instead of building the release one.)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/measure-viewer}
layout=${2:-gaps-obstacles}

need() {
    if ! command -v "$1" >/dev/null 2>&1; then
        echo "error: $1 is missing: install it with \`apt-get install $2\`" >&2
        exit 2
    fi
}
need "${CHROMIUM:-chromium}" chromium
need node nodejs

bin=${SWARM_HH:-}
if [ -z "$bin" ]; then
    cargo build --release --quiet
    bin=${CARGO_TARGET_DIR:-target}/release/swarm-hh
fi
"$bin" run --layout "$layout" --robots 10 --iterations 50 --trace --out "$out"
"$bin" view "$out"
echo "trace.jsonl: $(stat -c %s "$out/trace.jsonl") bytes; replay.html: $(stat -c %s "$out/replay.html") bytes"
node --experimental-websocket scripts/measure-viewer.mjs "$out/replay.html" 5 5
