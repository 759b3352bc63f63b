"use strict";
// The player: playback state (a time in ticks), controls and keyboard, and `window.viewer`, the
// page's API for tests and measurements. In the address, `#frame=K` shows frame K on load
// (`iteration=N`: the first frame of iteration N), `height=PX` fixes the facade's height on screen (else it fits the window), and `bench=S`
// plays at 1× for S seconds and writes the intervals between drawn frames to `data-bench`.

const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256];

(function main() {
  const started = performance.now();
  const trace = parseTrace(document.getElementById("trace").textContent);
  const { header, frames, grids, falls, iterations } = trace;
  const colourOf = behaviourColours(header);
  const world = document.getElementById("world"), timeline = document.getElementById("timeline");
  const status = document.getElementById("status"), clock = document.getElementById("clock");
  const detail = document.getElementById("detail"), playButton = document.getElementById("play");
  const speedSelect = document.getElementById("speed"), iterationInput = document.getElementById("iteration");
  const dirtCache = new Map();
  const state = { tick: 0, frame: 0, playing: false, speed: 8, last: null, view: null, shown: [], onDraw: null };
  const lastTick = frames[frames.length - 1].tick;
  const hash = new URLSearchParams(location.hash.slice(1));

  document.body.dataset.frames = String(frames.length);
  document.body.dataset.robots = String(header.robots);
  fillLegend();
  for (const s of SPEEDS) speedSelect.add(new Option(`${s}×`, String(s), s === state.speed, s === state.speed));
  iterationInput.max = String(iterations.length);

  /** The dirt image in force at `tick` (the last grid taken at or before it), decoded once. */
  function dirtAt(tick) {
    if (!grids.length) return null;
    const i = lastAtOrBefore(grids, tick);
    if (!dirtCache.has(i)) dirtCache.set(i, { grid: grids[i], image: dirtImage(grids[i], decodeGrid(grids[i])) });
    return dirtCache.get(i);
  }

  /** The robots at `tick`: frame k's, moved part of the way to frame k + 1's between frames. */
  function robotsAt(tick) {
    const k = lastAtOrBefore(frames, tick), a = frames[k], b = frames[k + 1];
    const f = b && tick > a.tick ? (tick - a.tick) / (b.tick - a.tick) : 0;
    const next = f > 0 ? new Map(b.robots.map((r) => [r[0], r])) : null;
    return a.robots.map((r) => {
      const q = next && next.get(r[0]);
      if (!q) return { id: r[0], x: r[1], y: r[2], heading: r[3], tag: r[4] };
      const turn = Math.atan2(Math.sin(q[3] - r[3]), Math.cos(q[3] - r[3]));
      return { id: r[0], x: r[1] + f * (q[1] - r[1]), y: r[2] + f * (q[2] - r[2]), heading: r[3] + f * turn, tag: r[4] };
    });
  }

  function layout() {
    const dpr = window.devicePixelRatio || 1;
    const main = document.querySelector("main"), aside = document.querySelector("aside");
    const width = Math.max(200, main.clientWidth - aside.offsetWidth - 44);
    const height = Number(hash.get("height")) || Math.max(200, window.innerHeight - 250);
    const view = worldView(header.facade, width, height);
    world.style.width = `${view.width}px`;
    world.style.height = `${view.height}px`;
    world.width = Math.round(view.width * dpr);
    world.height = Math.round(view.height * dpr);
    timeline.width = Math.round(timeline.clientWidth * dpr);
    timeline.height = Math.round(timeline.clientHeight * dpr);
    state.view = view;
    state.dpr = dpr;
    document.body.dataset.viewport = `${window.innerWidth}x${window.innerHeight}@${dpr}`;
  }

  function draw() {
    const began = performance.now();
    const { view, dpr, tick } = state;
    const ctx = world.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawFacade(ctx, view, header.facade, dirtAt(tick));
    const robots = robotsAt(tick);
    const k = lastAtOrBefore(frames, tick);
    const fallen = falls.filter((f) => f.tick <= tick);
    drawSwarm(ctx, view, header.robot_radius_m, robots, frames[k].links, fallen, colourOf);
    const tctx = timeline.getContext("2d");
    tctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawTimeline(tctx, timeline.width / dpr, timeline.height / dpr, trace, tick, colourOf);
    state.shown = robots;
    // Text and attributes change only with the frame: a page that relays out on every
    // animation frame drops frames.
    if (k !== state.frame || !state.playing) {
      state.frame = k;
      describeFrame(k, tick, robots.length);
    }
    if (state.onDraw) state.onDraw(began, performance.now() - began);
  }

  function describeFrame(k, tick, live) {
    if (!state.playing) document.body.dataset.frame = String(k);
    const it = iterationAt(header, iterations, tick);
    const time = frames[k].tick * header.tick_s;
    clock.textContent = `frame ${k}/${frames.length - 1} · t = ${time.toFixed(1)} s · iteration ${it}/${header.iterations}`;
    status.textContent = `${live} robots live, ${frames[k].lost} lost · ${frames[k].links.length} docking links` +
      (it > 0 && iterations[it - 1] ? ` · chosen for this iteration: ${iterations[it - 1].chosen || "none"}` : "");
  }

  function setTick(tick) {
    state.tick = Math.max(0, Math.min(lastTick, tick));
    draw();
  }

  function setFrame(k) {
    pause();
    const i = Math.max(0, Math.min(frames.length - 1, Math.round(k)));
    setTick(frames[i].tick);
    document.body.dataset.state = JSON.stringify(shownRobots());
    return i;
  }

  function play() {
    if (state.playing) return;
    if (state.tick >= lastTick) state.tick = 0;
    state.playing = true;
    state.last = null;
    playButton.textContent = "⏸";
    requestAnimationFrame(advance);
  }

  function pause() {
    state.playing = false;
    playButton.textContent = "▶";
    document.body.dataset.frame = String(state.frame);
  }

  function advance(now) {
    if (!state.playing) return;
    if (state.last !== null) {
      const ticks = ((now - state.last) / 1000) * state.speed / header.tick_s;
      setTick(state.tick + ticks);
      if (state.tick >= lastTick) { pause(); return; }
    }
    state.last = now;
    requestAnimationFrame(advance);
  }

  function setSpeed(speed) {
    state.speed = speed;
    speedSelect.value = String(speed);
  }

  function stepSpeed(by) {
    const i = SPEEDS.indexOf(state.speed) + by;
    setSpeed(SPEEDS[Math.max(0, Math.min(SPEEDS.length - 1, i))]);
  }

  /** Frame 0 for iteration 0, else the first frame of iteration `n`. */
  function goToIteration(n) {
    const clamped = Math.max(0, Math.min(iterations.length, Math.round(n)));
    const tick = clamped === 0 ? 0 : (clamped - 1) * header.iteration_ticks + 1;
    const k = lastAtOrBefore(frames, tick);
    return setFrame(frames[k].tick < tick && k + 1 < frames.length ? k + 1 : k);
  }

  /** The robots drawn now, in metres and in page pixels (their centres), with their colour. */
  function shownRobots() {
    const box = world.getBoundingClientRect();
    return state.shown.map((b) => ({
      id: b.id, x: b.x, y: b.y, heading: b.heading, tag: b.tag, colour: colourOf(b.tag),
      px: box.left + window.scrollX + state.view.x(b.x), py: box.top + window.scrollY + state.view.y(b.y),
    }));
  }

  function fillLegend() {
    const legend = document.getElementById("legend"), key = document.getElementById("key");
    const item = (list, colour, text, square) => {
      const li = document.createElement("li");
      li.innerHTML = `<span class="swatch${square ? " square" : ""}" style="background:${colour}"></span>`;
      li.append(text);
      list.append(li);
    };
    for (const name of header.behaviours) item(legend, css(colourOf(name)), name);
    item(legend, css(NO_BEHAVIOUR), "none / other");
    if (grids.length) {
      item(key, css(DIRTY), "dirt", true);
      item(key, css(CLEAN), "clean", true);
    } else item(key, css(CLEAN), "surface", true);
    item(key, DROP, "gap or drop", true);
    item(key, OBSTACLE, "obstacle", true);
    item(key, BARRIER, "barrier", true);
    item(key, LINK, "docking link", true);
    item(key, FALL, "robot fell (×)", true);
  }

  function scrub(event) {
    const box = timeline.getBoundingClientRect();
    const tick = ((event.clientX - box.left) / box.width) * lastTick;
    setFrame(lastAtOrBefore(frames, tick));
  }

  function describe(event) {
    const box = timeline.getBoundingClientRect();
    const tick = ((event.clientX - box.left) / box.width) * lastTick;
    const it = iterations[iterationAt(header, iterations, tick) - 1];
    detail.textContent = it
      ? `iteration ${it.iteration}: ${it.chosen || "no choice"} · ${header.metric.name} ${it.metric.toFixed(3)} ${header.metric.unit}` +
        ` · agreement ${(100 * it.agreement).toFixed(0)} % · ${it.vote_rounds} vote round${it.vote_rounds === 1 ? "" : "s"}` +
        ` · ${it.robots_alive} alive, ${it.robots_lost} lost`
      : "";
  }

  playButton.onclick = () => (state.playing ? pause() : play());
  document.getElementById("first").onclick = () => setFrame(0);
  document.getElementById("last").onclick = () => setFrame(frames.length - 1);
  document.getElementById("back").onclick = () => setFrame(state.frame - 1);
  document.getElementById("forward").onclick = () => setFrame(state.frame + 1);
  speedSelect.onchange = () => setSpeed(Number(speedSelect.value));
  iterationInput.onchange = () => goToIteration(Number(iterationInput.value));
  timeline.onpointerdown = (e) => { timeline.setPointerCapture(e.pointerId); scrub(e); };
  timeline.onpointermove = (e) => { describe(e); if (e.buttons) scrub(e); };
  window.onresize = () => { layout(); draw(); };
  document.addEventListener("keydown", (e) => {
    if (e.target === iterationInput) return;
    const it = iterationAt(header, iterations, state.tick);
    const actions = {
      " ": () => (state.playing ? pause() : play()),
      ArrowLeft: () => (e.shiftKey ? goToIteration(it - 1) : setFrame(state.frame - 1)),
      ArrowRight: () => (e.shiftKey ? goToIteration(it + 1) : setFrame(state.frame + 1)),
      Home: () => setFrame(0),
      End: () => setFrame(frames.length - 1),
      "+": () => stepSpeed(1), "=": () => stepSpeed(1), "-": () => stepSpeed(-1),
      g: () => iterationInput.focus(),
    };
    if (actions[e.key]) { e.preventDefault(); actions[e.key](); }
  });

  window.viewer = {
    frames: frames.length, robots: header.robots, header,
    setFrame, getFrame: () => state.frame, goToIteration, play, pause, setSpeed,
    isPlaying: () => state.playing, shownRobots, frame: (k) => frames[k],
  };

  layout();
  if (hash.has("iteration")) goToIteration(Number(hash.get("iteration")));
  else setFrame(hash.has("frame") ? Number(hash.get("frame")) : 0);
  document.body.dataset.firstFrameMs = (performance.now() - started).toFixed(1);
  document.body.dataset.sinceNavigationMs = performance.now().toFixed(1);
  if (hash.has("bench")) bench(Number(hash.get("bench")) || 5);

  /** Plays at 1× for `seconds` and writes the intervals between drawn frames to data-bench. */
  function bench(seconds) {
    const stamps = [], costs = [];
    state.onDraw = (began, cost) => { stamps.push(began); costs.push(cost); };
    setSpeed(1);
    play();
    setTimeout(() => {
      pause();
      state.onDraw = null;
      const gaps = stamps.slice(1).map((t, i) => t - stamps[i]).sort((a, b) => a - b);
      const median = gaps[gaps.length >> 1] || 0;
      costs.sort((a, b) => a - b);
      document.body.dataset.bench = JSON.stringify({
        drawn: stamps.length, seconds, median_interval_ms: median,
        fps: stamps.length / seconds, p99_interval_ms: gaps[Math.floor(gaps.length * 0.99)] || 0,
        max_interval_ms: gaps[gaps.length - 1] || 0,
        dropped: gaps.filter((g) => g > 1.5 * median).length,
        draw_median_ms: costs[costs.length >> 1] || 0, draw_max_ms: costs[costs.length - 1] || 0,
      });
    }, seconds * 1000);
  }
})();
