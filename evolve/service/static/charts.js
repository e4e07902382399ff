// Inline-SVG charts for the dashboard. Hand-written because the service ships without any
// network access (no CDN), and two small charts do not justify bundling a plotting library.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";

function svgElement(name, attributes, text) {
  const element = document.createElementNS(SVG_NS, name);
  for (const [key, value] of Object.entries(attributes || {})) element.setAttribute(key, value);
  if (text !== undefined) element.textContent = text;
  return element;
}

// About five round tick values from at most ``low`` to at least ``high``.
function niceTicks(low, high, { count = 5, integer = false } = {}) {
  if (!(high > low)) { high = low + 1; }
  const raw = (high - low) / count;
  const power = Math.pow(10, Math.floor(Math.log10(raw)));
  let step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
  if (integer) step = Math.max(1, Math.round(step));
  const ticks = [];
  for (let v = Math.floor(low / step) * step; ; v += step) {
    ticks.push(Number(v.toFixed(10)));
    if (v >= high - step * 1e-9) break;
  }
  return ticks;
}

// Line chart of several series [{name, cls, points: [[x, y], ...]}] into an <svg>.
function drawLineChart(svg, series, { xLabel, yLabel }) {
  svg.replaceChildren();
  const box = svg.viewBox.baseVal;
  const margin = { left: 52, right: 14, top: 28, bottom: 40 };
  const width = box.width - margin.left - margin.right;
  const height = box.height - margin.top - margin.bottom;
  const points = series.flatMap((s) => s.points).filter((p) => Number.isFinite(p[1]));
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  const xTicks = niceTicks(Math.min(1, ...xs), Math.max(2, ...xs), { integer: true });
  const yTicks = niceTicks(Math.min(0, ...ys), Math.max(1, ...ys));
  const [x0, x1] = [xTicks[0], xTicks[xTicks.length - 1]];
  const [y0, y1] = [yTicks[0], yTicks[yTicks.length - 1]];
  const sx = (x) => margin.left + ((x - x0) / (x1 - x0)) * width;
  const sy = (y) => margin.top + height - ((y - y0) / (y1 - y0)) * height;
  for (const y of yTicks) {
    svg.append(svgElement("line", { class: "grid", x1: sx(x0), x2: sx(x1), y1: sy(y), y2: sy(y) }));
    svg.append(svgElement("text", { x: margin.left - 6, y: sy(y) + 4, "text-anchor": "end" }, String(y)));
  }
  for (const x of xTicks) {
    svg.append(svgElement("text", { x: sx(x), y: sy(y0) + 16, "text-anchor": "middle" }, String(x)));
  }
  svg.append(svgElement("line", { class: "axis", x1: sx(x0), x2: sx(x1), y1: sy(y0), y2: sy(y0) }));
  svg.append(svgElement("line", { class: "axis", x1: sx(x0), x2: sx(x0), y1: sy(y0), y2: sy(y1) }));
  svg.append(svgElement("text", { x: margin.left + width / 2, y: box.height - 6, "text-anchor": "middle" }, xLabel));
  svg.append(svgElement("text", {
    x: 12, y: margin.top + height / 2, "text-anchor": "middle",
    transform: `rotate(-90 12 ${margin.top + height / 2})`,
  }, yLabel));
  series.forEach((s, index) => {
    const valid = s.points.filter((p) => Number.isFinite(p[1]));
    const line = svgElement("polyline", {
      class: s.cls, "data-points": valid.length,
      points: valid.map((p) => `${sx(p[0]).toFixed(1)},${sy(p[1]).toFixed(1)}`).join(" "),
    });
    svg.append(line);
    for (const p of valid) {
      svg.append(svgElement("circle", { cx: sx(p[0]), cy: sy(p[1]), r: 2.5, class: `legend-${s.cls}` }));
    }
    const lx = margin.left + 10 + index * 120;
    svg.append(svgElement("rect", { x: lx, y: 8, width: 12, height: 4, class: `legend-${s.cls}` }));
    svg.append(svgElement("text", { x: lx + 16, y: 14 }, s.name));
  });
}

// Top view (x, y in m) of a trajectory [[t, x, y, z], ...], equal scales, in cm.
function drawTrajectory(svg, trajectory) {
  svg.replaceChildren();
  const box = svg.viewBox.baseVal;
  if (!trajectory || trajectory.length < 2) {
    svg.append(svgElement("text", { x: box.width / 2, y: box.height / 2, "text-anchor": "middle" }, "no trajectory yet"));
    return;
  }
  const xs = trajectory.map((p) => p[1] * 100);
  const ys = trajectory.map((p) => p[2] * 100);
  const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1) * 1.15;
  const cx = (Math.max(...xs) + Math.min(...xs)) / 2;
  const cy = (Math.max(...ys) + Math.min(...ys)) / 2;
  const margin = 30;
  const size = box.width - 2 * margin;
  const sx = (x) => margin + ((x - cx) / span + 0.5) * size;
  const sy = (y) => margin + (0.5 - (y - cy) / span) * size;
  svg.append(svgElement("rect", { x: margin, y: margin, width: size, height: size, class: "grid", fill: "none" }));
  svg.append(svgElement("polyline", {
    class: "path", "data-points": trajectory.length,
    points: xs.map((x, i) => `${sx(x).toFixed(1)},${sy(ys[i]).toFixed(1)}`).join(" "),
  }));
  svg.append(svgElement("circle", { cx: sx(xs[0]), cy: sy(ys[0]), r: 4, class: "legend-mean" }));
  svg.append(svgElement("circle", { cx: sx(xs.at(-1)), cy: sy(ys.at(-1)), r: 4, class: "legend-best" }));
  svg.append(svgElement("text", { x: margin, y: box.height - 8 }, `box ${span.toFixed(1)} cm · blue start · red end`));
}
