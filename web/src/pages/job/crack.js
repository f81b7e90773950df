// The crack viewer panel (Figs. 3-6, 11-14): a snapshot slider, the displacement
// magnification, what to draw, the legend and the viewer. The macro-crack (the job's breaks
// flagged macro_crack) is fetched once, after the first snapshot is drawn, and drawn over
// every snapshot.
import { api } from '../../api.js';
import { h, clear } from '../../dom.js';
import { num, int } from '../../format.js';
import { CrackViewer, ROLE_COLORS } from '../../views/crack_viewer.js';

// Fills box from store (snapshotStore, loaded) of job `id`. onShown() is called after each
// snapshot drawn. Returns {destroy()}.
export function crackPanel(box, store, id, onShown) {
  const viewer = new CrackViewer();
  const list = store.list;
  const start = list.indexOf(store.peak());
  const slider = h('input', { type: 'range', id: 'snap-slider', min: '0', max: String(list.length - 1), step: '1',
    value: String(start >= 0 ? start : list.length - 1), 'aria-describedby': 'snap-label', oninput: () => show() });
  const label = h('output', { id: 'snap-label', for: 'snap-slider' });
  const magIn = h('input', { type: 'number', id: 'magnification', min: '0', max: '100000', step: '10', value: '100',
    oninput: () => viewer.setMagnification(Number(magIn.value)) });
  const toggle = (key, text, on) => {
    const cb = h('input', { type: 'checkbox', id: `show-${key}`, checked: on, onchange: () => viewer.setShow(key, cb.checked) });
    return h('label', { class: 'check', for: `show-${key}` }, cb, ` ${text}`);
  };
  // Disabled until the breaks say which bonds form the macro-crack; stays so for a result
  // that records none (older results) or whose breaks could not be loaded.
  const macroToggle = toggle('macro', 'macro-crack', true);
  const macroBox = macroToggle.querySelector('input');
  const macroNote = h('span', { id: 'macro-note', class: 'hint' });
  // state: 'loading', 'shown', 'none' (not recorded, or no bond in it) or 'failed'.
  const setMacroState = (state, why) => {
    macroBox.disabled = state !== 'shown'; macroBox.dataset.state = state;
    macroToggle.title = why; macroNote.textContent = why ? ` (${why})` : '';
  };
  setMacroState('loading', 'loading');
  const sw = (color, text) => h('span', { class: 'swatch-item' }, h('span', { class: 'swatch', style: { background: color } }), text);
  clear(box,
    h('div', { class: 'controls' },
      h('label', { for: 'snap-slider' }, 'Snapshot (strain)'), slider, label,
      h('label', { for: 'magnification' }, 'Displacement magnification ×'), magIn,
      h('button', { type: 'button', class: 'small', onclick: () => { magIn.value = '0'; viewer.setMagnification(0); } }, 'Non-deformed (×0)'),
      toggle('particles', 'particles', true), toggle('bonds', 'bond network', false), toggle('broken', 'broken bonds', true),
      macroToggle, macroNote),
    h('p', { class: 'legend' }, sw(ROLE_COLORS.weak, 'weak (zero cohesion)'), sw(ROLE_COLORS.top, 'moved (top row)'),
      sw(ROLE_COLORS.bottom, 'blocked (bottom row)'), sw(ROLE_COLORS.other, 'other'), sw(ROLE_COLORS.bond, 'bond'), sw(ROLE_COLORS.broken, 'broken bond'),
      h('span', { id: 'macro-legend', class: 'swatch-item' }, h('span', { class: 'swatch', style: { background: ROLE_COLORS.macro } }), 'macro-crack')),
    viewer.canvas,
    h('p', { class: 'hint' }, 'Wheel or + / − to zoom, drag or arrow keys to pan, 0 to fit (click the picture first). Magnification 0 shows the non-deformed specimen as in Figs. 5, 6 and 13, 14.'));

  let seq = 0, alive = true, macroAsked = false;
  // A failed fetch leaves the viewer as it was: broken bonds in red, no macro-crack.
  async function loadMacroCrack() {
    macroAsked = true;
    let bonds = null, state = 'shown', why = '';
    try {
      bonds = await api.macroCrackBonds(id);
      if (!bonds) { state = 'none'; why = 'not recorded for this result'; }
      else if (!bonds.length) { state = 'none'; why = 'no broken bond in it'; }
    } catch (e) {
      state = 'failed'; why = `could not load the breaks: ${e.message}`;
    }
    if (!alive) return;
    viewer.setMacroCrack(bonds);
    setMacroState(state, why);
  }

  async function show() {
    const meta = list[Number(slider.value)];
    const mine = ++seq;
    const head = `${meta.label}: ε_y = ${num(meta.strain_percent, 4)} %, σ_y = ${num(meta.stress_mpa, 4)} MPa`;
    label.value = `${head} (loading…)`;
    try {
      const s = await store.get(meta.name);
      if (mine !== seq || !alive) return;
      viewer.setSnapshot(s);
      const broken = s.intact.length - s.intact.reduce((a, v) => a + v, 0);
      label.value = `${head}, ${int(broken)} broken of ${int(s.intact.length)} bonds · ${int(s.n)} particles`;
      // After the first snapshot, so the breaks do not hold up the first picture.
      if (!macroAsked) loadMacroCrack();
      onShown();
    } catch (e) {
      if (mine === seq) label.value = `${meta.name}: could not load (${e.message})`;
    }
  }
  show();
  return { destroy: () => { alive = false; viewer.destroy(); } };
}
