// A job's snapshots, each fetched once and shared by the crack, force and fluid views.
import { api } from '../../api.js';

// {list, load(), get(name), peak(), nearest(strain)}: list is adapt.snapshotList() once load() resolved.
export function snapshotStore(id) {
  const cache = new Map();
  const store = {
    list: [],
    async load() { store.list = await api.snapshots(id); return store.list; },
    get(name) {
      if (!cache.has(name)) {
        const p = api.snapshot(id, name);
        cache.set(name, p);
        p.catch(() => cache.delete(name));
      }
      return cache.get(name);
    },
    // The snapshot at the peak (not the ones before or after it), or null.
    peak() { return store.list.find((s) => /peak/.test(s.label) && !/pre|post/.test(s.label)) || null; },
    // The peak snapshot, else the one nearest to the strain [%].
    nearest(strain) {
      let best = store.peak() || store.list[0] || null;
      if (store.peak()) return best;
      for (const s of store.list) if (Math.abs(s.strain_percent - strain) < Math.abs(best.strain_percent - strain)) best = s;
      return best;
    },
  };
  return store;
}

// Current particle positions [m] of a snapshot (adapt.snapshot).
export function positionsOf(s) {
  const x = new Float64Array(s.n), y = new Float64Array(s.n);
  for (let i = 0; i < s.n; i++) { x[i] = s.x0[i] + s.ux[i]; y[i] = s.y0[i] + s.uy[i]; }
  return { x, y };
}

// The reference box of the specimen, particles' radii included [m].
export function boundsOf(s) {
  let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
  for (let i = 0; i < s.n; i++) {
    const r = s.radius[i];
    xmin = Math.min(xmin, s.x0[i] - r); xmax = Math.max(xmax, s.x0[i] + r);
    ymin = Math.min(ymin, s.y0[i] - r); ymax = Math.max(ymax, s.y0[i] + r);
  }
  return { xmin, xmax, ymin, ymax };
}
