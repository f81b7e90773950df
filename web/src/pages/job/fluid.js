// The pore fluid panel (Fig. 18): a snapshot and a quantity to colour by, velocity arrows,
// the colour bar.
import { h, clear } from '../../dom.js';
import { num, int, withUnit } from '../../format.js';
import { FluidView } from '../../views/fluid_view.js';
import { colorBar } from '../../views/specimen_canvas.js';
import { positionsOf, boundsOf } from './snapshots.js';

const TITLES = { pressure_mpa: 'Pore pressure', liquid_fraction: 'Liquid fraction', vapour_fraction: 'Vapour fraction' };

// store: snapshotStore (loaded). Returns {destroy()}.
export function fluidPanel(box, store) {
  const view = new FluidView();
  const peak = store.nearest(NaN);
  const sel = h('select', { id: 'fluid-snap', onchange: () => show(sel.value) },
    store.list.filter((s) => s.fluid).map((s) => h('option', { value: s.name, selected: s === peak }, `${s.label} (ε_y ${num(s.strain_percent, 4)} %)`)));
  const qty = h('select', { id: 'fluid-qty', onchange: () => { view.setQuantity(qty.value); legend(); } },
    h('option', { value: 'pressure_mpa' }, 'pore pressure [MPa]'), h('option', { value: 'liquid_fraction' }, 'liquid fraction [-]'),
    h('option', { value: 'vapour_fraction' }, 'vapour fraction [-]'));
  const vec = h('input', { type: 'checkbox', id: 'fluid-vectors', checked: true, onchange: () => view.setVectors(vec.checked) });
  const bar = h('div', { class: 'colorbar-box' });
  const info = h('p', { class: 'hint', 'aria-live': 'polite' });
  const legend = () => {
    const [lo, hi] = view.range;
    const p = qty.value === 'pressure_mpa';
    clear(bar, colorBar(TITLES[qty.value], lo, hi, p ? 'MPa' : '', (v) => num(v, p ? 6 : 3)));
  };
  clear(box,
    h('div', { class: 'controls' },
      h('label', { for: 'fluid-snap' }, 'Snapshot'), sel,
      h('label', { for: 'fluid-qty' }, 'Colour by'), qty,
      h('label', { class: 'check', for: 'fluid-vectors' }, vec, ' velocity vectors')),
    bar, view.canvas, info);

  async function show(name) {
    try {
      const s = await store.get(name);
      if (!s.fluid) { info.textContent = 'This snapshot holds no pore fluid.'; view.setFluid(null); return; }
      view.setFluid(s.fluid, positionsOf(s), boundsOf(s));
      legend();
      let vmax = 0;
      for (let k = 0; k < s.fluid.n; k++) vmax = Math.max(vmax, Math.hypot(s.fluid.vx[k], s.fluid.vy[k]));
      info.textContent = `${int(s.fluid.n)} virtual pores; largest pore fluid speed ${withUnit(vmax, 'm/s')} (the longest arrow).`;
    } catch (e) { info.textContent = `Could not load the snapshot: ${e.message}`; }
  }
  show(sel.value);
  return { destroy: () => view.destroy() };
}
