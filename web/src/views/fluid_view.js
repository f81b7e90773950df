// The pore fluid (Fig. 18): each virtual pore filled by its pressure, liquid fraction or
// vapour fraction (cavitation) (the triangle of its three particles, or a disc at its
// centroid when the particles are not known), and the pore fluid velocity as arrows scaled
// to the largest speed.
import { SpecimenCanvas, viridis } from './specimen_canvas.js';

export class FluidView extends SpecimenCanvas {
  constructor(label = 'Pore fluid: pressure, liquid fraction or vapour fraction per pore, velocity vectors') {
    super(label, 560);
    this.fluid = null; this.pos = null;
    this.quantity = 'pressure_mpa';
    this.vectors = true;
    this.range = [0, 1];
  }

  setFluid(fluid, pos, bounds) {
    this.fluid = fluid; this.pos = pos;
    if (bounds) this.setBounds(bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax);
    this.updateRange();
    this.resize();
    this.schedule();
  }

  setQuantity(q) { this.quantity = q; this.updateRange(); this.schedule(); }
  setVectors(on) { this.vectors = on; this.schedule(); }

  updateRange() {
    const v = this.fluid && this.fluid[this.quantity];
    if (!v || !v.length) { this.range = [0, 1]; return; }
    let lo = Infinity, hi = -Infinity;
    for (const x of v) if (Number.isFinite(x)) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
    if (this.quantity === 'liquid_fraction') { lo = Math.min(lo, 0); hi = Math.max(hi, 1); }
    // Vapour fills few pores and little of each: scale from 0 to the largest share, so that
    // a small cavity still stands out; with no vapour anywhere, the full 0..1 scale.
    if (this.quantity === 'vapour_fraction') { lo = Math.min(lo, 0); if (!(hi > 0)) hi = 1; }
    if (!(hi > lo)) { hi = lo + (Math.abs(lo) * 1e-6 || 1e-9); }
    this.range = [lo, hi];
  }

  paint(ctx, v) {
    const f = this.fluid;
    if (!f || !f.n) return;
    const vals = f[this.quantity];
    const [lo, hi] = this.range;
    const tri = f.a && f.b && f.c && this.pos;
    const X = (x) => v.ox + x * v.s, Y = (y) => v.oy - y * v.s;
    const rDisc = Math.max(1.5, Math.sqrt((v.W * v.H) / Math.max(1, f.n)) * 0.35);
    for (let k = 0; k < f.n; k++) {
      ctx.fillStyle = vals ? viridis((vals[k] - lo) / (hi - lo)) : '#9ecae1';
      ctx.beginPath();
      if (tri) {
        const p = this.pos;
        ctx.moveTo(X(p.x[f.a[k]]), Y(p.y[f.a[k]]));
        ctx.lineTo(X(p.x[f.b[k]]), Y(p.y[f.b[k]]));
        ctx.lineTo(X(p.x[f.c[k]]), Y(p.y[f.c[k]]));
        ctx.closePath();
      } else {
        ctx.arc(X(f.x[k]), Y(f.y[k]), rDisc, 0, 2 * Math.PI);
      }
      ctx.fill();
    }
    if (!this.vectors || !f.vx || !f.vy) return;
    let vmax = 0;
    for (let k = 0; k < f.n; k++) vmax = Math.max(vmax, Math.hypot(f.vx[k], f.vy[k]));
    if (!(vmax > 0)) return;
    const maxLen = Math.max(8, rDisc * 4) * v.dpr;
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 1 * v.dpr;
    ctx.beginPath();
    for (let k = 0; k < f.n; k++) {
      const sp = Math.hypot(f.vx[k], f.vy[k]);
      if (!(sp > vmax * 0.02)) continue;
      const x0 = X(f.x[k]), y0 = Y(f.y[k]);
      const len = (sp / vmax) * maxLen;
      const dx = (f.vx[k] / sp) * len, dy = -(f.vy[k] / sp) * len;
      const x1 = x0 + dx, y1 = y0 + dy;
      ctx.moveTo(x0, y0); ctx.lineTo(x1, y1);
      const hx = dx * 0.3, hy = dy * 0.3;
      ctx.moveTo(x1, y1); ctx.lineTo(x1 - hx - hy * 0.6, y1 - hy + hx * 0.6);
      ctx.moveTo(x1, y1); ctx.lineTo(x1 - hx + hy * 0.6, y1 - hy - hx * 0.6);
    }
    ctx.stroke();
    this.vmax = vmax;
  }
}
