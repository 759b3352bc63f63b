// Measures a replay page in headless Chromium over the DevTools protocol: the time to its first
// frame (from navigation start, and from the viewer's script start) and the frame rate when
// playing at 1× (intervals between drawn frames, and frames later than 1.5× the median).
//
//   node --experimental-websocket scripts/measure-viewer.mjs PAGE.html [SECONDS] [LOADS]
//
// Needs Chromium (`apt-get install chromium`, or CHROMIUM=/path) and Node 20+.
import { spawn } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";

const [page, seconds = "5", loads = "5"] = process.argv.slice(2);
if (!page) { console.error("usage: measure-viewer.mjs PAGE.html [SECONDS] [LOADS]"); process.exit(2); }
const url = `file://${resolve(page)}`;
const profile = mkdtempSync(join(tmpdir(), "measure-viewer-"));
const port = 9300 + (process.pid % 500);
const chromium = spawn(process.env.CHROMIUM || "chromium", [
  "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--window-size=1280,900",
  `--remote-debugging-port=${port}`, `--user-data-dir=${profile}`, "about:blank",
], { stdio: "ignore" });

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function target() {
  for (let i = 0; i < 100; i++) {
    try {
      const list = await (await fetch(`http://127.0.0.1:${port}/json/list`)).json();
      const p = list.find((t) => t.type === "page");
      if (p) return p.webSocketDebuggerUrl;
    } catch { /* not up yet */ }
    await sleep(100);
  }
  throw new Error("chromium did not open its DevTools port");
}

function session(ws) {
  let id = 0;
  const pending = new Map();
  ws.onmessage = (m) => {
    const msg = JSON.parse(m.data);
    if (msg.id && pending.has(msg.id)) { pending.get(msg.id)(msg); pending.delete(msg.id); }
  };
  return (method, params = {}) => new Promise((r) => {
    pending.set(++id, r);
    ws.send(JSON.stringify({ id, method, params }));
  });
}

async function evaluate(send, expression) {
  const r = await send("Runtime.evaluate", { expression, returnByValue: true });
  return r.result && r.result.result ? r.result.result.value : undefined;
}

async function waitFor(send, expression, timeoutMs) {
  const until = Date.now() + timeoutMs;
  while (Date.now() < until) {
    const v = await evaluate(send, expression);
    if (v !== undefined && v !== null) return v;
    await sleep(50);
  }
  throw new Error(`timed out waiting for ${expression}`);
}

try {
  const ws = new WebSocket(await target());
  await new Promise((r) => (ws.onopen = r));
  const send = session(ws);
  await send("Runtime.enable");
  const first = [];
  for (let i = 0; i < Number(loads); i++) {
    // A new query string each time: a whole new load, not a jump within the page.
    await send("Page.navigate", { url: `${url}?load=${i}` });
    const since = await waitFor(send, "document.body && document.body.dataset.sinceNavigationMs", 30000);
    const script = await evaluate(send, "document.body.dataset.firstFrameMs");
    first.push({ since_navigation_ms: Number(since), viewer_script_ms: Number(script) });
  }
  await send("Page.navigate", { url: `${url}?load=bench#bench=${seconds}` });
  const bench = JSON.parse(await waitFor(send, "document.body && document.body.dataset.bench", (Number(seconds) + 30) * 1000));
  const sorted = first.map((f) => f.since_navigation_ms).sort((a, b) => a - b);
  console.log(JSON.stringify({
    page, first_frame: first, first_frame_median_ms: sorted[sorted.length >> 1],
    first_frame_max_ms: sorted[sorted.length - 1], playback_1x: bench,
  }, null, 2));
  ws.close();
} finally {
  chromium.kill();
  await sleep(200);
  rmSync(profile, { recursive: true, force: true });
}
