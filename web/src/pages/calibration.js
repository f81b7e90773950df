// Calibration page: status and progress, why it stopped, a convergence plot per target
// (the mean over the seeds per iteration with its min-max band, and the target), the free
// parameters per iteration, the seed scatter at the end, and the calibrated set with a
// button that starts a study from it. Followed through its own event stream
// (/api/v1/events?calibration=ID: the state at once, then each change), no polling.
import { api } from '../api.js';
import { h, clear, note, progressBar, setProgress, statusBadge, section } from '../dom.js';
import { num, time } from '../format.js';
import * as live from '../live.js';
import * as adapt from '../adapt.js';
import { linePlot, PALETTE } from '../plots.js';
import { parseList } from '../sweep.js';

export function calibrationPage(root, id) {
  const st = { cal: null, alive: true, plots: [] };
  const head = h('div');
  const plots = h('div', { id: 'convergence' });
  const table = h('div', { id: 'iteration-table' });
  const result = h('div', { id: 'calibration-result' });
  clear(root, h('h1', { tabindex: '-1' }, `Calibration #${id}`), head,
    section('Convergence per target', null, plots),
    section('Iterations', null, table),
    section('Calibrated parameter set', null, result));

  let bar, facts, status, reason, cancel;
  async function load() {
    let cal;
    try { cal = await api.calibration(id); } catch (e) {
      clear(head, e.status === 404 ? note(`There is no calibration #${id}.`, 'error') : note(`Could not load the calibration: ${e.message}`, 'error'));
      return;
    }
    show(cal);
    // Then its own event stream: its state at once, then each change (no polling).
    if (st.alive && !st.off) st.off = live.follow(`calibration=${id}`, (ev) => { if (ev.type === 'calibration') show(adapt.calibration(ev.data)); });
  }

  function show(cal) {
    if (!st.alive || String(cal.id) !== String(id)) return;
    const first = !st.cal;
    const changed = !st.cal || JSON.stringify(st.cal.iterations) !== JSON.stringify(cal.iterations) || st.cal.status !== cal.status;
    st.cal = cal;
    if (first) renderHead();
    updateHead();
    if (changed) { renderPlots(); renderTable(); renderResult(); }
  }

  function renderHead() {
    const c = st.cal;
    bar = progressBar(c.progress.fraction, `progress of calibration ${c.id}`);
    facts = h('p', { class: 'facts', 'aria-live': 'polite', id: 'calibration-facts' });
    status = h('span', { id: 'calibration-status' });
    reason = h('p', { id: 'calibration-reason', 'aria-live': 'polite' });
    cancel = h('button', { type: 'button', id: 'cancel-calibration', onclick: async () => {
      cancel.disabled = true;
      try { await api.cancelCalibration(id); await load(); } catch (e) { facts.textContent = `Cancel failed: ${e.message}`; }
      cancel.disabled = false;
    } }, 'Cancel calibration');
    const targets = Object.entries(c.targets).map(([k, v]) => h('li', null, h('code', null, k), ` = ${num(v, 6)}`));
    clear(head,
      h('div', { class: 'status-line' }, status, ` created ${time(c.created_at)}; free: `, c.free.map((f, i) => [i ? ', ' : '', h('code', null, f)]),
        `; seeds ${c.seeds.join(', ')}; tolerance ${num(c.tolerance * 100, 3)} %`),
      h('div', { class: 'progress-line' }, bar, facts, cancel),
      reason,
      h('h3', null, 'Targets'), h('ul', null, targets));
  }

  function updateHead() {
    const c = st.cal;
    setProgress(bar, c.progress.fraction);
    clear(status, statusBadge(c.status));
    facts.textContent = `iteration ${c.progress.iteration} of at most ${c.max_iterations}` +
      (c.status === 'running' ? `, ${c.progress.jobs_done}/${c.progress.jobs_total} jobs of this iteration done` : '');
    reason.textContent = c.stop_reason ? `Stopped: ${c.stop_reason}. ${c.message}` : '';
    cancel.hidden = c.status !== 'running';
  }

  function renderPlots() {
    for (const p of st.plots) p.destroy();
    st.plots = [];
    const c = st.cal;
    const measured = c.iterations.filter((it) => it.status === 'measured');
    if (!measured.length) { clear(plots, note('The first iteration is running; the convergence appears as iterations finish.', 'empty')); return; }
    clear(plots);
    const grid = h('div', { class: 'grid2' });
    plots.append(grid);
    Object.entries(c.targets).forEach(([name, target], i) => {
      const box = h('div', { class: 'subplot', 'data-target': name }, h('h3', null, `${String.fromCharCode(97 + i)}) ${name}`));
      grid.append(box);
      const x = measured.map((it) => it.index);
      const m = (key) => measured.map((it) => it.targets[name]?.[key] ?? null);
      const plot = linePlot(box, {
        label: `${name} per iteration: mean over the seeds, min-max band, and the target ${target}`,
        xLabel: 'iteration', yLabel: name, height: 260,
        series: [
          { label: 'mean over seeds', color: PALETTE[0], points: true, width: 2 },
          { label: 'min', color: '#7fa7e0', dash: [4, 3], width: 1 },
          { label: 'max', color: '#7fa7e0', dash: [4, 3], width: 1 },
          { label: `target ${num(target, 6)}`, color: PALETTE[1], dash: [6, 4], width: 1.5 },
        ],
        bands: [{ series: [3, 2], fill: 'rgba(31,78,156,0.12)' }],
        caption: measured.map((it) => `#${it.index}: ${num(it.targets[name]?.mean, 4)} (${num((it.targets[name]?.error ?? NaN) * 100, 3)} %)`).join('; '),
      }, [x, m('mean'), m('min'), m('max'), x.map(() => target)]);
      st.plots.push(plot);
    });
  }

  function renderTable() {
    const c = st.cal;
    const targets = Object.keys(c.targets);
    clear(table, h('table', { class: 'data', id: 'calibration-iterations' },
      h('thead', null, h('tr', null, h('th', { scope: 'col' }, 'Iteration'),
        c.free.map((f) => h('th', { scope: 'col' }, f)),
        targets.map((t) => h('th', { scope: 'col' }, `${t} mean ± sd`)),
        h('th', { scope: 'col' }, 'largest error'), h('th', { scope: 'col' }, 'studies'))),
      h('tbody', null, c.iterations.map((it) => h('tr', { 'data-iteration': it.index, class: it.index === c.best_iteration ? 'best' : null },
        h('td', { class: 'num' }, `${it.index}${it.index === c.best_iteration ? ' (best)' : ''}`),
        c.free.map((f) => h('td', { class: 'num' }, num(it.parameters[f], 5))),
        targets.map((t) => h('td', { class: 'num' }, it.targets[t] ? `${num(it.targets[t].mean, 4)} ± ${num(it.targets[t].std, 2)}` : '–')),
        h('td', { class: 'num' }, it.max_error == null ? it.status : `${num(it.max_error * 100, 3)} %`),
        h('td', null, Object.entries(it.studies).map(([k, sid]) => [h('a', { href: `#/studies/${sid}` }, `#${sid}`), ` ${k} `])))))));
  }

  function renderResult() {
    const c = st.cal;
    if (c.best_iteration == null) { clear(result, note('The set appears here once an iteration has been measured.', 'empty')); return; }
    const sweep = h('input', { id: 'calibrated-study-saturation', type: 'text', value: '0', autocomplete: 'off', 'aria-describedby': 'calibrated-study-hint' });
    const msg = h('p', { 'aria-live': 'polite' });
    const start = h('button', { type: 'button', class: 'primary', id: 'study-from-calibration', onclick: async () => {
      start.disabled = true;
      try {
        const sat = parseList(sweep.value);
        const s = await api.createStudy({ base: c.result_parameters, sweep: { seed: c.seeds, ...(sat.length ? { saturation: sat } : {}) } });
        location.hash = `#/studies/${s.id}`;
      } catch (e) { msg.textContent = `Not created: ${e.message}`; start.disabled = false; }
    } }, 'Start a study from this set');
    const scatter = c.iterations[c.best_iteration]?.targets || {};
    clear(result,
      h('p', null, c.status === 'succeeded' ? 'Every target is met within the tolerance with:' : `The best iteration so far (#${c.best_iteration}):`),
      h('ul', { id: 'calibrated-parameters' }, Object.entries(c.parameters).map(([k, v]) => h('li', null, h('code', null, k), ` = ${num(v, 6)}`))),
      h('h3', null, 'Seed scatter'),
      h('ul', null, Object.entries(scatter).map(([t, s]) => h('li', null, h('code', null, t), ': ',
        (s.values || []).map((v) => `seed ${v.seed}: ${num(v.value, 4)}`).join(', ')))),
      h('div', { class: 'field' }, h('label', { for: 'calibrated-study-saturation' }, 'Saturations for the study'), sweep,
        h('p', { class: 'hint', id: 'calibrated-study-hint' }, `A study over the seeds ${c.seeds.join(', ')} and these saturations, from the calibrated set (base: ${JSON.stringify(c.result_parameters)}).`)),
      h('p', { class: 'actions' }, start), msg);
  }

  load();
  return () => { st.alive = false; if (st.off) st.off(); for (const p of st.plots) p.destroy(); };
}
