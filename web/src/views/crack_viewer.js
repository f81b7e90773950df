// The crack viewer (Figs. 3-6 and 11-14): particles coloured by role (weak pink, moved top
// row blue, blocked bottom row green, others grey) at x0 + m u with a displacement
// magnification m (the paper's 100; 0 shows the non-deformed specimen as in Figs. 5, 6),
// the bond network and the broken bonds in red, those of the macro-crack (the cluster of
// broken bonds found at the end of the run, docs/MODEL.md "Crack pattern") dark red and
// wider, on top. Draws with one canvas path per colour, so 100,000 particles repaint in a
// few tens of milliseconds.
import { SpecimenCanvas } from './specimen_canvas.js';

export const ROLE_COLORS = {
  weak: '#e377c2', top: '#2f6fdb', bottom: '#2ca02c', other: '#b8b8b8',
  bond: '#d9b400', broken: '#e00000', macro: '#7a0000',
};

export class CrackViewer extends SpecimenCanvas {
  constructor(label = 'Crack viewer: particles, bond network and broken bonds') {
    super(label, 560);
    this.snap = null;
    this.magnification = 100;
    this.show = { particles: true, bonds: false, broken: true, macro: true };
    this.groups = null;
    this.macro = null;      // the macro-crack's bond indices, or null (none recorded)
    this.macroMask = null;  // per bond of the snapshot: 1 in the macro-crack
  }

  // snap: adapt.snapshot() shape merged with the specimen (x0, y0, ux, uy, radius, role,
  // weak, bondA, bondB, intact).
  setSnapshot(snap) {
    const first = !this.snap || this.snap.n !== snap.n;
    if (!this.snap || this.snap.bondA?.length !== snap.bondA?.length) this.macroMask = null;
    this.snap = snap;
    if (first) {
      this.groups = colorGroups(snap);
      let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
      for (let i = 0; i < snap.n; i++) {
        const r = snap.radius ? snap.radius[i] : 0;
        xmin = Math.min(xmin, snap.x0[i] - r); xmax = Math.max(xmax, snap.x0[i] + r);
        ymin = Math.min(ymin, snap.y0[i] - r); ymax = Math.max(ymax, snap.y0[i] + r);
      }
      if (snap.n) this.setBounds(xmin, xmax, ymin, ymax);
      this.resize();
    }
    this.schedule();
  }

  // bonds: adapt.macroCrackBonds() (ascending bond indices) or null: drawn as other broken
  // bonds then, as before the macro-crack was recorded.
  setMacroCrack(bonds) { this.macro = bonds && bonds.length ? bonds : null; this.macroMask = null; this.schedule(); }

  // The mask over the snapshot's nb bonds, built once (indices past nb are not this specimen's).
  macroMaskFor(nb) {
    if (!this.macro) return null;
    if (!this.macroMask || this.macroMask.length !== nb) {
      this.macroMask = new Uint8Array(nb);
      for (const k of this.macro) if (k < nb) this.macroMask[k] = 1;
    }
    return this.macroMask;
  }

  setMagnification(m) { this.magnification = Number.isFinite(m) ? m : 0; this.schedule(); }
  setShow(key, on) { this.show[key] = on; this.schedule(); }

  paint(ctx, v) {
    const s = this.snap;
    if (!s || !s.n) return;
    const m = this.magnification, n = s.n;
    const X = new Float32Array(n), Y = new Float32Array(n);
    for (let i = 0; i < n; i++) {
      X[i] = v.ox + (s.x0[i] + m * (s.ux ? s.ux[i] : 0)) * v.s;
      Y[i] = v.oy - (s.y0[i] + m * (s.uy ? s.uy[i] : 0)) * v.s;
    }
    if (this.show.particles) {
      ctx.globalAlpha = this.show.bonds ? 0.55 : 1;
      for (const [color, idx] of this.groups) {
        ctx.fillStyle = color;
        ctx.beginPath();
        for (let k = 0; k < idx.length; k++) {
          const i = idx[k];
          const r = (s.radius ? s.radius[i] : 5e-4) * v.s;
          if (X[i] < -r || Y[i] < -r || X[i] > v.W + r || Y[i] > v.H + r) continue;
          if (r < 1.2) ctx.rect(X[i] - r, Y[i] - r, 2 * r, 2 * r);
          else { ctx.moveTo(X[i] + r, Y[i]); ctx.arc(X[i], Y[i], r, 0, 2 * Math.PI); }
        }
        ctx.fill();
      }
      ctx.globalAlpha = 1;
    }
    if (!s.bondA || !s.bondB) return;
    const nb = s.bondA.length;
    const lw = Math.max(0.6, Math.min(2.5, 0.05e-3 * v.s)) ;
    if (this.show.bonds) {
      ctx.strokeStyle = ROLE_COLORS.bond;
      ctx.lineWidth = lw;
      ctx.beginPath();
      for (let k = 0; k < nb; k++) {
        if (s.intact && !s.intact[k]) continue;
        const a = s.bondA[k], b = s.bondB[k];
        ctx.moveTo(X[a], Y[a]); ctx.lineTo(X[b], Y[b]);
      }
      ctx.stroke();
    }
    // With the macro-crack shown, its bonds are left out of the red path and drawn after it,
    // so they stay visible where the red of other breaks crowds around them.
    const macro = this.show.macro && s.intact ? this.macroMaskFor(nb) : null;
    if (this.show.broken && s.intact) {
      ctx.strokeStyle = ROLE_COLORS.broken;
      ctx.lineWidth = Math.max(1.5 * v.dpr, lw * 2);
      ctx.lineCap = 'round';
      ctx.beginPath();
      for (let k = 0; k < nb; k++) {
        if (s.intact[k] || (macro && macro[k])) continue;
        const a = s.bondA[k], b = s.bondB[k];
        ctx.moveTo(X[a], Y[a]); ctx.lineTo(X[b], Y[b]);
      }
      ctx.stroke();
    }
    let drawn = 0;
    if (macro) {
      ctx.strokeStyle = ROLE_COLORS.macro;
      ctx.lineWidth = Math.max(3 * v.dpr, lw * 3.5);
      ctx.lineCap = 'round';
      ctx.beginPath();
      for (let k = 0; k < nb; k++) {
        if (s.intact[k] || !macro[k]) continue;
        const a = s.bondA[k], b = s.bondB[k];
        ctx.moveTo(X[a], Y[a]); ctx.lineTo(X[b], Y[b]);
        drawn++;
      }
      ctx.stroke();
    }
    // The macro-crack's bonds drawn (broken in this snapshot), for the page and the tests.
    this.canvas.dataset.macroDrawn = String(drawn);
  }
}

// Particle indices per colour: weak first (pink), then top (blue), bottom and fixed
// (green), the rest grey. Role codes: 0 free, 1 bottom, 2 top, 3 fixed.
function colorGroups(s) {
  const lists = { other: [], bottom: [], top: [], weak: [] };
  for (let i = 0; i < s.n; i++) {
    const role = s.role ? s.role[i] : 0;
    if (s.weak && s.weak[i]) lists.weak.push(i);
    else if (role === 2) lists.top.push(i);
    else if (role === 1 || role === 3) lists.bottom.push(i);
    else lists.other.push(i);
  }
  return Object.entries(lists).map(([k, idx]) => [ROLE_COLORS[k], Int32Array.from(idx)]);
}
