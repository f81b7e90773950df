// The force network at the peak (Fig. 8): compressive and tensile normal forces side by
// side, drawn on the particle positions of the peak snapshot.
import { h, clear } from '../../dom.js';
import { num, int, withUnit } from '../../format.js';
import { ForceView } from '../../views/force_view.js';
import { positionsOf, boundsOf } from './snapshots.js';

// net: adapt.forceNetwork(); store: snapshotStore (loaded). Returns {destroy()}.
export async function forcePanel(box, net, store) {
  const meta = store.nearest(net.strain_percent);
  const s = meta ? await store.get(meta.name) : null;
  const pos = s && positionsOf(s), bounds = s && boundsOf(s);
  const comp = new ForceView(+1, 'Compressive normal forces at the peak, line width by force');
  const tens = new ForceView(-1, 'Tensile normal forces at the peak, line width by force');
  const count = (sgn) => { let n = 0; for (const f of net.normal) if (f * sgn > 0) n++; return n; };
  const capC = h('figcaption'), capT = h('figcaption');
  clear(box,
    h('p', { class: 'hint' }, `At ε_y = ${num(net.strain_percent, 4)} %. Line width grows with the normal force; the widest line is the largest force of its kind.`),
    h('div', { class: 'grid2' }, h('figure', null, capC, comp.canvas), h('figure', null, capT, tens.canvas)));
  comp.setNetwork(net, pos, bounds);
  tens.setNetwork(net, pos, bounds);
  capC.textContent = `a) Compressive forces: ${int(count(1))} interactions, largest ${withUnit(comp.maxForce, 'N')}`;
  capT.textContent = `b) Tensile forces: ${int(count(-1))} interactions, largest ${withUnit(tens.maxForce, 'N')}`;
  return { destroy: () => { comp.destroy(); tens.destroy(); } };
}
