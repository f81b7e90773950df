// A canvas that shows the specimen in model coordinates (m, y up) with zoom and pan by
// mouse wheel, drag and keyboard (+ - arrows, 0 to fit). Views subclass it and implement
// paint(ctx, view); drawing is coalesced to one frame.
import { h } from '../dom.js';

export class SpecimenCanvas {
  constructor(label, height = 460) {
    this.canvas = h('canvas', { class: 'specimen-canvas', tabindex: '0', role: 'img', 'aria-label': label });
    this.height = height;
    this.bounds = { xmin: 0, xmax: 1, ymin: 0, ymax: 1 };
    this.zoom = 1; this.panX = 0; this.panY = 0;
    this.pending = false;
    this.lastPaintMs = 0;
    this.attachInput();
    this.ro = new ResizeObserver(() => this.resize());
    this.ro.observe(this.canvas);
  }

  setBounds(xmin, xmax, ymin, ymax) {
    const padX = (xmax - xmin) * 0.04 || 1e-3, padY = (ymax - ymin) * 0.04 || 1e-3;
    this.bounds = { xmin: xmin - padX, xmax: xmax + padX, ymin: ymin - padY, ymax: ymax + padY };
  }

  resize() {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(200, this.canvas.clientWidth);
    const bw = this.bounds.xmax - this.bounds.xmin, bh = this.bounds.ymax - this.bounds.ymin;
    const hgt = Math.min(this.height, Math.round(w * (bh / bw))) || this.height;
    this.canvas.style.height = `${hgt}px`;
    const W = Math.round(w * dpr), H = Math.round(hgt * dpr);
    if (this.canvas.width !== W || this.canvas.height !== H) {
      this.canvas.width = W; this.canvas.height = H;
      this.schedule();
    }
  }

  // Model-to-pixel transform for the current zoom and pan.
  view() {
    const W = this.canvas.width, H = this.canvas.height;
    const b = this.bounds;
    const base = Math.min(W / (b.xmax - b.xmin), H / (b.ymax - b.ymin));
    const s = base * this.zoom;
    const cx = (b.xmin + b.xmax) / 2, cy = (b.ymin + b.ymax) / 2;
    const ox = W / 2 - cx * s + this.panX, oy = H / 2 + cy * s + this.panY;
    return { s, ox, oy, W, H, dpr: window.devicePixelRatio || 1 };
  }

  schedule() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => { this.pending = false; this.draw(); });
  }

  draw() {
    if (!this.canvas.width) this.resize();
    const ctx = this.canvas.getContext('2d');
    const t0 = performance.now();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    this.paint(ctx, this.view());
    this.lastPaintMs = performance.now() - t0;
    this.canvas.dataset.paintMs = this.lastPaintMs.toFixed(1);
    this.canvas.dataset.painted = String((Number(this.canvas.dataset.painted) || 0) + 1);
  }

  paint() {}

  attachInput() {
    const c = this.canvas;
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const r = c.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
      this.zoomAt(Math.exp(-e.deltaY * 0.0015), (e.clientX - r.left) * dpr, (e.clientY - r.top) * dpr);
    }, { passive: false });
    let drag = null;
    c.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY }; c.setPointerCapture(e.pointerId); });
    c.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dpr = window.devicePixelRatio || 1;
      this.panX += (e.clientX - drag.x) * dpr; this.panY += (e.clientY - drag.y) * dpr;
      drag = { x: e.clientX, y: e.clientY };
      this.schedule();
    });
    c.addEventListener('pointerup', () => { drag = null; });
    c.addEventListener('keydown', (e) => {
      const step = 40;
      const keys = {
        '+': () => this.zoomAt(1.25), '=': () => this.zoomAt(1.25), '-': () => this.zoomAt(0.8),
        ArrowLeft: () => { this.panX += step; }, ArrowRight: () => { this.panX -= step; },
        ArrowUp: () => { this.panY += step; }, ArrowDown: () => { this.panY -= step; },
        0: () => { this.zoom = 1; this.panX = 0; this.panY = 0; },
      };
      if (keys[e.key]) { e.preventDefault(); keys[e.key](); this.schedule(); }
    });
  }

  zoomAt(f, px, py) {
    const v = this.view();
    if (px === undefined) { px = v.W / 2; py = v.H / 2; }
    const nz = Math.max(0.2, Math.min(200, this.zoom * f));
    f = nz / this.zoom;
    // Keep the model point under (px, py) in place.
    const cxp = v.W / 2 + this.panX, cyp = v.H / 2 + this.panY;
    this.panX = px - (px - cxp) * f - v.W / 2;
    this.panY = py - (py - cyp) * f - v.H / 2;
    this.zoom = nz;
    this.schedule();
  }

  destroy() { this.ro.disconnect(); }
}

// Colour maps for scalar fields: viridis stops, linear interpolation.
const VIRIDIS = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
export function viridis(t) {
  t = Math.max(0, Math.min(1, Number.isFinite(t) ? t : 0)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(t)), f = t - i;
  const a = VIRIDIS[i], b = VIRIDIS[i + 1];
  return `rgb(${Math.round(a[0] + (b[0] - a[0]) * f)},${Math.round(a[1] + (b[1] - a[1]) * f)},${Math.round(a[2] + (b[2] - a[2]) * f)})`;
}

export function colorBar(label, min, max, unit, format) {
  const stops = [];
  for (let i = 0; i <= 10; i++) stops.push(`${viridis(i / 10)} ${i * 10}%`);
  return h('div', { class: 'colorbar', role: 'img', 'aria-label': `${label} from ${format(min)} to ${format(max)} ${unit}` },
    h('span', { class: 'colorbar-label' }, label),
    h('span', null, format(min)),
    h('span', { class: 'colorbar-ramp', style: { background: `linear-gradient(to right, ${stops.join(',')})` } }),
    h('span', null, `${format(max)} ${unit}`));
}
