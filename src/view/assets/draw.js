"use strict";
// Painting: the facade (drops, surfaces, dirt, obstacles, barriers), docking links, robots with
// their heading, falls, and the timeline of iterations.

const COLOURS = {
  sweeping: [31, 119, 180], bridging: [214, 39, 40], exploring: [44, 160, 44],
  circling: [148, 103, 189], flocking: [255, 127, 14],
};
const EXTRA_COLOURS = [[23, 190, 207], [227, 119, 194], [188, 189, 34], [140, 86, 75]];
const NO_BEHAVIOUR = [127, 127, 127];
const DROP = "#2b2b2b", OBSTACLE = "#555a60", BARRIER = "#7a7f87", LINK = "#111", FALL = "#e0115f";
const CLEAN = [244, 241, 232], DIRTY = [154, 123, 79];

/** The colour of each behaviour (the repository's in its order, then any other tag seen). */
function behaviourColours(header) {
  const colours = new Map();
  let extra = 0;
  for (const name of header.behaviours) {
    colours.set(name, COLOURS[name] || EXTRA_COLOURS[extra++ % EXTRA_COLOURS.length]);
  }
  return (tag) => colours.get(tag) || COLOURS[tag] || NO_BEHAVIOUR;
}

const css = (rgb) => `rgb(${rgb[0]},${rgb[1]},${rgb[2]})`;

/** Metres to canvas pixels for a facade drawn in a box of `width` × `height` pixels, y up. */
function worldView(facade, width, height) {
  const margin = 0.45;
  const w = facade.width_m + 2 * margin, h = facade.height_m + 2 * margin;
  const scale = Math.min(width / w, height / h);
  return {
    scale, width: w * scale, height: h * scale,
    x: (x) => (x + margin) * scale,
    y: (y) => (facade.height_m + margin - y) * scale,
  };
}

/** An off-screen image of a dirt grid, one pixel per cell, cells without dirt transparent. */
function dirtImage(grid, codes) {
  const canvas = document.createElement("canvas");
  canvas.width = grid.nx; canvas.height = grid.ny;
  const ctx = canvas.getContext("2d");
  const image = ctx.createImageData(grid.nx, grid.ny);
  for (let j = 0; j < grid.ny; j++) {
    const row = (grid.ny - 1 - j) * grid.nx;
    for (let i = 0; i < grid.nx; i++) {
      const code = codes[j * grid.nx + i], p = 4 * (row + i);
      if (code === 255) continue;
      const d = code / 254;
      for (let c = 0; c < 3; c++) image.data[p + c] = CLEAN[c] + (DIRTY[c] - CLEAN[c]) * d;
      image.data[p + 3] = 255;
    }
  }
  ctx.putImageData(image, 0, 0);
  return canvas;
}

/** The facade under the robots: drops, surfaces (clean, or the dirt image), obstacles, barriers. */
function drawFacade(ctx, view, facade, dirt) {
  ctx.fillStyle = DROP;
  ctx.fillRect(0, 0, view.width, view.height);
  // Under a dirt map, a surface's edge cells whose centres lie off it stay as dirty as they began.
  ctx.fillStyle = css(dirt ? DIRTY : CLEAN);
  for (const s of facade.surfaces) rect(ctx, view, s);
  if (dirt) {
    ctx.imageSmoothingEnabled = false;
    const g = dirt.grid;
    ctx.drawImage(dirt.image, view.x(g.x0), view.y(g.y0 + g.ny * g.cell_m),
      g.nx * g.cell_m * view.scale, g.ny * g.cell_m * view.scale);
  }
  ctx.fillStyle = OBSTACLE;
  for (const o of facade.obstacles) {
    if (o.shape === "disk") disk(ctx, view, o.x, o.y, o.radius_m, true);
    else rect(ctx, view, { x_min: o.x - o.half_width_m, y_min: o.y - o.half_height_m,
      x_max: o.x + o.half_width_m, y_max: o.y + o.half_height_m });
  }
  ctx.fillStyle = BARRIER;
  for (const b of facade.barriers) rect(ctx, view, b);
}

/**
 * Robots (`[{id, x, y, heading, tag}]`) as disks of their behaviour's colour with a white heading
 * wedge at the front; docking links as dark bars from body to body (never over a centre);
 * falls as crosses where the robots left.
 */
function drawSwarm(ctx, view, radius, robots, links, falls, colourOf) {
  const r = radius * view.scale;
  for (const b of robots) {
    const cx = view.x(b.x), cy = view.y(b.y), ux = Math.cos(b.heading), uy = -Math.sin(b.heading);
    ctx.fillStyle = css(colourOf(b.tag));
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 1;
    disk(ctx, view, b.x, b.y, radius, true, true);
    ctx.beginPath();
    ctx.moveTo(cx + 0.92 * r * ux, cy + 0.92 * r * uy);
    ctx.lineTo(cx + 0.5 * r * ux - 0.28 * r * uy, cy + 0.5 * r * uy + 0.28 * r * ux);
    ctx.lineTo(cx + 0.5 * r * ux + 0.28 * r * uy, cy + 0.5 * r * uy - 0.28 * r * ux);
    ctx.closePath();
    ctx.fillStyle = "#fff";
    ctx.fill();
  }
  const byId = new Map(robots.map((b) => [b.id, b]));
  ctx.strokeStyle = LINK;
  ctx.lineWidth = Math.max(2, 0.12 * r);
  for (const [a, b] of links) {
    const p = byId.get(a), q = byId.get(b);
    if (!p || !q) continue;
    const dx = q.x - p.x, dy = q.y - p.y, d = Math.hypot(dx, dy) || 1;
    const s = 0.6 * radius / d;
    ctx.beginPath();
    ctx.moveTo(view.x(p.x + s * dx), view.y(p.y + s * dy));
    ctx.lineTo(view.x(q.x - s * dx), view.y(q.y - s * dy));
    ctx.stroke();
  }
  ctx.strokeStyle = FALL;
  ctx.lineWidth = Math.max(2, 0.15 * r);
  for (const f of falls) {
    const cx = view.x(f.x), cy = view.y(f.y), k = 0.6 * r;
    ctx.beginPath();
    ctx.moveTo(cx - k, cy - k); ctx.lineTo(cx + k, cy + k);
    ctx.moveTo(cx + k, cy - k); ctx.lineTo(cx - k, cy + k);
    ctx.stroke();
  }
}

/**
 * The timeline: one bar per iteration across its ticks, as tall as its metric and coloured by
 * the chosen behaviour, a dot per vote round above it, and a cursor at `tick`.
 */
function drawTimeline(ctx, width, height, trace, tick, colourOf) {
  const last = trace.frames[trace.frames.length - 1].tick || 1;
  const top = 18, base = height - 4;
  const metrics = trace.iterations.map((it) => it.metric);
  const max = Math.max(1e-9, ...metrics);
  ctx.clearRect(0, 0, width, height);
  const x = (t) => (t / last) * width;
  for (const it of trace.iterations) {
    const x0 = x(it.tick - trace.header.iteration_ticks), x1 = x(it.tick);
    const h = (base - top - 8) * Math.max(0, it.metric) / max;
    ctx.fillStyle = it.chosen ? css(colourOf(it.chosen)) : css(NO_BEHAVIOUR);
    ctx.fillRect(x0 + 1, base - h, Math.max(1, x1 - x0 - 2), h);
    ctx.fillStyle = "#333";
    for (let v = 0; v < Math.min(it.vote_rounds, 5); v++) {
      ctx.fillRect(x0 + 2 + 5 * v, top - 2, 3, 3);
    }
  }
  ctx.fillStyle = "#555";
  ctx.font = "11px system-ui, sans-serif";
  const m = trace.header.metric;
  ctx.fillText(`${m.name} per iteration (max ${max.toFixed(2)} ${m.unit}); dots: vote rounds`, 4, 11);
  ctx.fillStyle = "#000";
  ctx.fillRect(Math.round(x(tick)) - 1, 0, 2, height);
}

function rect(ctx, view, r) {
  ctx.fillRect(view.x(r.x_min), view.y(r.y_max),
    (r.x_max - r.x_min) * view.scale, (r.y_max - r.y_min) * view.scale);
}

function disk(ctx, view, x, y, radius, fill, stroke) {
  ctx.beginPath();
  ctx.arc(view.x(x), view.y(y), radius * view.scale, 0, 2 * Math.PI);
  if (fill) ctx.fill();
  if (stroke) ctx.stroke();
}
