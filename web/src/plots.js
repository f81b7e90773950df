// Line plots on uPlot (canvas). One wrapper so every figure has the same axes, legend,
// accessible label and resize behaviour.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { h } from './dom.js';

export const PALETTE = ['#1f4e9c', '#c0392b', '#2e8b57', '#8e44ad', '#d35400', '#16a085',
  '#7f8c8d', '#b8860b', '#2c3e50', '#e84393'];

// Colour of a saturation alpha_q in [0, 1]: dry black, then orange (low) through green to
// deep blue (saturated), so neighbouring saturations stay apart.
export function saturationColor(s) {
  const t = Math.max(0, Math.min(1, Number(s) || 0));
  if (t === 0) return '#111111';
  return `hsl(${Math.round(25 + 200 * t)}, 75%, ${Math.round(45 - 8 * t)}%)`;
}

// container: an element; opts: {label, xLabel, yLabel, y2Label, series: [{label, color,
// dash, width, scale ('y' or 'y2'), points, noLine}], bands, height, xRange, caption}.
// data: [x, y1, ...].
export function linePlot(container, opts, data) {
  const width = () => Math.max(280, Math.floor(container.clientWidth || 600));
  const height = opts.height || 300;
  const hasY2 = opts.series.some((s) => s.scale === 'y2');
  const axes = [
    { label: opts.xLabel, stroke: '#333', grid: { stroke: '#eee' }, size: 40 },
    { label: opts.yLabel, stroke: '#333', grid: { stroke: '#eee' }, size: 64, scale: 'y',
      values: (u, vals) => vals.map(tick) },
  ];
  if (hasY2) {
    axes.push({ label: opts.y2Label, side: 1, stroke: '#333', grid: { show: false }, size: 70,
      scale: 'y2', values: (u, vals) => vals.map(tick) });
  }
  const series = [{ label: opts.xLabel, value: (u, v) => (v == null ? '–' : tick(v)) }].concat(
    opts.series.map((s, i) => ({
      label: s.label,
      stroke: s.color || PALETTE[i % PALETTE.length],
      width: s.width ?? 1.75,
      dash: s.dash,
      scale: s.scale || 'y',
      spanGaps: true,
      fill: s.fill,
      points: s.points ? { show: true, size: 7, fill: s.color } : { show: false },
      paths: s.noLine ? () => null : undefined,
      value: (u, v) => (v == null ? '–' : tick(v)),
    })));
  const scales = { x: opts.xRange ? { time: false, auto: false, range: opts.xRange } : { time: false }, y: { auto: true } };
  if (hasY2) scales.y2 = { auto: true };
  const uopts = {
    width: width(), height, series, axes, scales, bands: opts.bands,
    legend: { show: true, live: true },
    cursor: { drag: { x: true, y: false }, focus: { prox: 16 } },
  };
  const wrap = h('figure', { class: 'plot', role: 'group', 'aria-label': opts.label });
  const caption = opts.caption ? h('figcaption', null, opts.caption) : null;
  container.append(wrap);
  const plotEl = h('div', { class: 'plot-canvas', role: 'img', 'aria-label': opts.label });
  wrap.append(plotEl);
  if (caption) wrap.append(caption);
  const u = new uPlot(uopts, clean(data), plotEl);
  const ro = new ResizeObserver(() => {
    const w = width();
    if (Math.abs(w - u.width) > 4) u.setSize({ width: w, height });
  });
  ro.observe(container);
  return {
    uplot: u,
    element: wrap,
    setData(d) { u.setData(clean(d)); },
    destroy() { ro.disconnect(); u.destroy(); wrap.remove(); },
  };
}

// uPlot draws gaps for null, not for NaN.
function clean(data) {
  return data.map((col, i) => (i === 0 ? col : Array.from(col, (v) => (v == null || Number.isNaN(v) ? null : v))));
}

function tick(v) {
  if (v == null) return '';
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(1);
  return String(Number(v.toPrecision(4)));
}

// Several curves with their own x values on one x axis (uPlot wants a shared x).
export function joinCurves(curves) {
  if (!curves.length) return [[]];
  return uPlot.join(curves.map((c) => [c.x, c.y]));
}
