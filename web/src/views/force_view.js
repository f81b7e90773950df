// The force network at the peak (Fig. 8): one canvas for the compressive and one for the
// tensile normal forces, each a line between the two particle centres whose width grows
// with the force magnitude. Lines are binned by width, one canvas path per bin.
import { SpecimenCanvas } from './specimen_canvas.js';

const BINS = 8;

export class ForceView extends SpecimenCanvas {
  // sign: +1 compressive (normal force > 0), -1 tensile.
  constructor(sign, label) {
    super(label, 420);
    this.sign = sign;
    this.color = sign > 0 ? '#1b2a6b' : '#d62728';
    this.lines = null;
    this.maxForce = 0;
  }

  // net: adapt.forceNetwork(); pos: {x, y} particle positions [m] (the peak snapshot).
  setNetwork(net, pos, bounds) {
    const n = net.normal ? net.normal.length : 0;
    const lines = [];
    let maxF = 0;
    for (let k = 0; k < n; k++) {
      const f = net.normal[k] * this.sign;
      if (!(f > 0)) continue;
      if (!pos) continue;
      const a = net.a[k], b = net.b[k];
      lines.push([pos.x[a], pos.y[a], pos.x[b], pos.y[b], f]);
      if (f > maxF) maxF = f;
    }
    this.lines = lines;
    this.maxForce = maxF;
    if (bounds) this.setBounds(bounds.xmin, bounds.xmax, bounds.ymin, bounds.ymax);
    this.resize();
    this.schedule();
  }

  paint(ctx, v) {
    if (!this.lines || !this.maxForce) return;
    const bins = Array.from({ length: BINS }, () => []);
    for (const l of this.lines) bins[Math.min(BINS - 1, Math.floor((l[4] / this.maxForce) * BINS))].push(l);
    ctx.strokeStyle = this.color;
    ctx.lineCap = 'round';
    const maxW = 6 * v.dpr;
    bins.forEach((ls, i) => {
      if (!ls.length) return;
      ctx.lineWidth = Math.max(0.4 * v.dpr, (maxW * (i + 1)) / BINS);
      ctx.beginPath();
      for (const [xa, ya, xb, yb] of ls) {
        ctx.moveTo(v.ox + xa * v.s, v.oy - ya * v.s);
        ctx.lineTo(v.ox + xb * v.s, v.oy - yb * v.s);
      }
      ctx.stroke();
    });
  }
}
