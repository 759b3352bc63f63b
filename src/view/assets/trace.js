"use strict";
// Reading the embedded trace (format version 1, docs/trace-format.md): the records by kind, and
// lookups by tick.

/** Parses the JSON Lines text into { header, frames, grids, falls, iterations, end }. */
function parseTrace(text) {
  const records = JSON.parse("[" + text.trim().split("\n").join(",") + "]");
  const trace = { header: null, frames: [], grids: [], falls: [], iterations: [], end: null };
  const lists = { frame: trace.frames, grid: trace.grids, fall: trace.falls, iteration: trace.iterations };
  for (const r of records) {
    if (r.kind === "header") trace.header = r;
    else if (r.kind === "end") trace.end = r;
    else if (lists[r.kind]) lists[r.kind].push(r);
  }
  if (!trace.header || !trace.end) throw new Error("the embedded trace has no header or no end record");
  return trace;
}

/** Index of the last item of `items` (sorted by .tick) whose tick is at most `tick`; 0 if none. */
function lastAtOrBefore(items, tick) {
  let lo = 0, hi = items.length - 1, found = 0;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (items[mid].tick <= tick) { found = mid; lo = mid + 1; } else hi = mid - 1;
  }
  return found;
}

/** The 1-based iteration running at `tick` (0 before the first tick), at most the last recorded. */
function iterationAt(header, iterations, tick) {
  if (tick <= 0) return 0;
  const running = Math.ceil(tick / header.iteration_ticks);
  return Math.min(running, Math.max(iterations.length, 1));
}

/** The cell codes of a grid record: 0..254 for values 0..1, 255 for cells without a value. */
function decodeGrid(grid) {
  const text = atob(grid.levels);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
  return bytes;
}
