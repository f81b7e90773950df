// Study page: status of the study's jobs, the summary table per job and per group (mean and
// spread over seeds), f_t against saturation per strain rate with the spread over seeds
// (Fig. 10), the stress-strain curves overlaid by saturation for each rate (Fig. 9), and
// the downloads.
import { api, downloads } from '../api.js';
import { h, clear, note, progressBar, setProgress, statusBadge, section } from '../dom.js';
import { num, time } from '../format.js';
import * as live from '../live.js';
import { linePlot, joinCurves, saturationColor, PALETTE } from '../plots.js';

const ACTIVE = new Set(['queued', 'running']);

// Mean, sample standard deviation (n - 1; 0 for one value), min and max.
export function stats(values) {
  const v = values.filter(Number.isFinite);
  const n = v.length;
  if (!n) return { n: 0, mean: NaN, std: NaN, min: NaN, max: NaN };
  const mean = v.reduce((a, x) => a + x, 0) / n;
  const std = n > 1 ? Math.sqrt(v.reduce((a, x) => a + (x - mean) ** 2, 0) / (n - 1)) : 0;
  return { n, mean, std, min: Math.min(...v), max: Math.max(...v) };
}

// Rows grouped by the series key (every swept axis except saturation and seed), then by
// saturation: [{key, label, points: [{saturation, rows, ft: stats}]}].
export function seriesOf(rows, axes) {
  const keyAxes = axes.filter((a) => a !== 'saturation' && a !== 'seed');
  const series = new Map();
  for (const r of rows) {
    const key = keyAxes.map((a) => `${a}=${r[a]}`).join(', ');
    if (!series.has(key)) series.set(key, { key, label: seriesLabel(keyAxes, r), rate: r.strain_rate_per_s, groups: new Map() });
    const s = series.get(key);
    const sat = r.saturation ?? 0;
    if (!s.groups.has(sat)) s.groups.set(sat, []);
    s.groups.get(sat).push(r);
  }
  return [...series.values()].map((s) => ({
    key: s.key, label: s.label, rate: s.rate,
    points: [...s.groups.entries()].sort((a, b) => a[0] - b[0]).map(([saturation, rs]) => ({
      saturation, rows: rs, ft: stats(rs.filter((r) => r.status === 'succeeded').map((r) => r.tensile_strength_mpa)),
    })),
  }));
}

function seriesLabel(keyAxes, r) {
  if (!keyAxes.length) return 'all jobs';
  return keyAxes.map((a) => (a === 'strain_rate_per_s' ? `strain rate ${num(r[a])} 1/s`
    : a === 'liquid_viscosity_pa_s' ? `μ_q ${num(r[a])} Pa·s` : `${a} ${r[a]}`)).join(', ');
}

export function studyPage(root, id) {
  const st = { study: null, summary: null, alive: true, plots: [], curves: new Map(), seed: null };
  const head = h('div');
  const fig10 = h('div', { id: 'fig10' });
  const fig9 = h('div', { id: 'fig9' });
  const tableBox = h('div', { id: 'summary-table' });
  const groupBox = h('div', { id: 'group-table' });
  clear(root, h('h1', { tabindex: '-1' }, `Study #${id}`), head,
    section('Tensile strength against saturation', 'Fig. 10', fig10),
    section('Stress against strain by saturation', 'Fig. 9', fig9),
    section('Summary per group (spread over seeds)', null, groupBox),
    section('Summary per job', null, tableBox));

  let bar, facts;
  async function load() {
    let study, summary;
    try {
      [study, summary] = await Promise.all([api.study(id), api.studySummary(id)]);
    } catch (e) {
      clear(head, e.status === 404 ? note(`There is no study #${id}.`, 'error') : note(`Could not load the study: ${e.message}`, 'error'));
      return;
    }
    if (!st.alive) return;
    const first = !st.study;
    st.study = study; st.summary = summary;
    if (first) renderHead(); else updateHead();
    renderTables();
    renderFig10();
    renderFig9();
  }

  function renderHead() {
    const s = st.study;
    bar = progressBar(s.fraction, `progress of study ${s.id}`);
    facts = h('p', { class: 'facts', 'aria-live': 'polite' });
    const cancel = h('button', { type: 'button', id: 'cancel-study', onclick: async () => {
      cancel.disabled = true;
      try { await api.cancelStudy(id); await load(); } catch (e) { facts.textContent = `Cancel failed: ${e.message}`; }
      cancel.disabled = false;
    } }, 'Cancel study');
    st.cancelBtn = cancel;
    const sweep = Object.entries(s.sweep).map(([k, v]) => h('li', null, h('code', null, k), `: ${Array.isArray(v) ? v.join(', ') : v}`));
    const base = Object.entries(s.base);
    clear(head,
      h('div', { class: 'status-line' }, h('span', { id: 'study-status' }, statusBadge(s.status)), ` ${s.kind}, created ${time(s.created_at)}`),
      h('div', { class: 'progress-line' }, bar, facts, cancel),
      h('div', { class: 'grid2' },
        h('div', null, h('h3', null, 'Sweep'), sweep.length ? h('ul', null, sweep) : note('No sweep axis.', 'empty')),
        h('div', null, h('h3', null, 'Base'), base.length
          ? h('ul', null, base.map(([k, v]) => h('li', null, h('code', null, k), `: ${JSON.stringify(v)}`)))
          : h('p', null, 'the paper’s defaults'))),
      h('p', { class: 'downloads' }, 'Downloads: ',
        h('a', { href: downloads.studySummaryCsv(id), download: `study-${id}-summary.csv` }, 'summary (CSV)'), ' · ',
        h('a', { href: downloads.studySummary(id), download: `study-${id}-summary.json` }, 'summary (JSON)'),
        ' · per job: curve CSV and HDF5 in the table below'));
    updateHead();
  }

  function updateHead() {
    const s = st.study;
    const c = s.counts;
    setProgress(bar, s.fraction);
    clear(head.querySelector('#study-status'), statusBadge(s.status));
    facts.textContent = `${s.job_count} jobs: ${c.succeeded} succeeded, ${c.running} running, ${c.queued} queued` +
      (c.failed ? `, ${c.failed} failed` : '') + (c.cancelled ? `, ${c.cancelled} cancelled` : '');
    st.cancelBtn.hidden = !ACTIVE.has(s.status);
  }

  function axes() {
    const a = st.summary.axes.length ? st.summary.axes : Object.keys(st.study.sweep);
    return a;
  }

  function renderTables() {
    const rows = st.summary.jobs;
    const ax = axes();
    if (!rows.length) { clear(tableBox, note('This study has no jobs.', 'empty')); clear(groupBox); return; }
    const figs = [['tensile_strength_mpa', 'fₜ [MPa]', 4], ['strain_at_peak_percent', 'strain at peak [%]', 4], ['elastic_modulus_gpa', 'E [GPa]', 4]];
    clear(tableBox, h('table', { class: 'data', id: 'study-jobs' },
      h('thead', null, h('tr', null, h('th', { scope: 'col' }, 'Job'), h('th', { scope: 'col' }, 'Status'),
        ax.map((a) => h('th', { scope: 'col' }, a)), figs.map(([, t]) => h('th', { scope: 'col' }, t)), h('th', { scope: 'col' }, 'Downloads'))),
      h('tbody', null, rows.map((r) => h('tr', { 'data-job': r.job_id },
        h('td', null, h('a', { href: `#/jobs/${r.job_id}` }, `#${r.job_id}`)),
        h('td', null, statusBadge(r.status)),
        ax.map((a) => h('td', { class: 'num' }, r[a] == null ? '–' : String(r[a]))),
        figs.map(([k, , d]) => h('td', { class: 'num' }, num(r[k], d))),
        h('td', null, r.status === 'succeeded' ? [h('a', { href: downloads.curveCsv(r.job_id) }, 'CSV'), ' ', h('a', { href: downloads.resultH5(r.job_id) }, 'HDF5')] : '–'))))));
    const groupAxes = ax.filter((a) => a !== 'seed');
    const groups = new Map();
    for (const r of rows) {
      const k = groupAxes.map((a) => r[a]).join('|');
      if (!groups.has(k)) groups.set(k, []);
      groups.get(k).push(r);
    }
    const fmt = (s, d) => (s.n ? `${num(s.mean, d)} ± ${num(s.std, 2)}` : '–');
    clear(groupBox, h('table', { class: 'data', id: 'study-groups' },
      h('caption', { class: 'visually-hidden' }, 'Mean ± sample standard deviation over the seeds'),
      h('thead', null, h('tr', null, groupAxes.map((a) => h('th', { scope: 'col' }, a)), h('th', { scope: 'col' }, 'jobs done'),
        figs.map(([, t]) => h('th', { scope: 'col' }, `${t} mean ± sd`)), h('th', { scope: 'col' }, 'fₜ min – max'))),
      h('tbody', null, [...groups.values()].map((rs) => {
        const ok = rs.filter((r) => r.status === 'succeeded');
        const s = Object.fromEntries(figs.map(([k]) => [k, stats(ok.map((r) => r[k]))]));
        const ft = s.tensile_strength_mpa;
        return h('tr', null, groupAxes.map((a) => h('td', { class: 'num' }, String(rs[0][a]))),
          h('td', { class: 'num' }, `${ok.length} / ${rs.length}`),
          figs.map(([k, , d]) => h('td', { class: 'num' }, fmt(s[k], d))),
          h('td', { class: 'num' }, ft.n ? `${num(ft.min, 4)} – ${num(ft.max, 4)}` : '–'));
      }))),
      h('p', { class: 'hint' }, st.summary.spread || 'Spread: sample standard deviation over the seeds.'));
  }

  function renderFig10() {
    for (const p of st.plots.filter((p) => p.fig === 10)) p.destroy();
    st.plots = st.plots.filter((p) => p.fig !== 10);
    const series = seriesOf(st.summary.jobs, axes());
    const any = series.some((s) => s.points.some((p) => p.ft.n));
    if (!any) { clear(fig10, note(ACTIVE.has(st.study.status) ? 'f_t appears here as the jobs finish.' : 'No job of this study has succeeded.', 'empty')); return; }
    clear(fig10);
    const grid = h('div', { class: 'grid2' });
    fig10.append(grid);
    const seeds = [...new Set(st.summary.jobs.map((r) => r.seed).filter((s) => s != null))];
    series.forEach((s, i) => {
      const box = h('div', { class: 'subplot' }, h('h3', null, `${String.fromCharCode(97 + i)}) ${s.label}`));
      grid.append(box);
      const x = s.points.map((p) => p.saturation);
      const data = [x, s.points.map((p) => p.ft.mean), s.points.map((p) => p.ft.min), s.points.map((p) => p.ft.max)];
      const ser = [
        { label: 'fₜ mean [MPa]', color: '#1f4e9c', points: true, width: 2 },
        { label: 'min over seeds', color: '#7fa7e0', dash: [4, 3], width: 1 },
        { label: 'max over seeds', color: '#7fa7e0', dash: [4, 3], width: 1 },
      ];
      seeds.forEach((seed, k) => {
        data.push(s.points.map((p) => { const r = p.rows.find((q) => q.seed === seed && q.status === 'succeeded'); return r ? r.tensile_strength_mpa : null; }));
        ser.push({ label: `seed ${seed}`, color: PALETTE[(k + 3) % PALETTE.length], points: true, noLine: true, width: 0 });
      });
      const plot = linePlot(box, {
        label: `Tensile strength f_t [MPa] against saturation alpha_q, ${s.label}: mean, min-max band over seeds, each seed`,
        xLabel: 'saturation α_q [-]', yLabel: 'fₜ [MPa]', series: ser, height: 280, xRange: [-0.05, 1.05],
        bands: [{ series: [3, 2], fill: 'rgba(31,78,156,0.12)' }],
        caption: s.points.map((p) => `α_q ${num(p.saturation)}: ${p.ft.n ? `${num(p.ft.mean, 4)} ± ${num(p.ft.std, 2)} MPa (n = ${p.ft.n})` : '–'}`).join('; '),
      }, data);
      plot.fig = 10;
      st.plots.push(plot);
    });
  }

  async function renderFig9() {
    const rows = st.summary.jobs.filter((r) => r.status === 'succeeded');
    if (!rows.length) { clear(fig9, note('The curves appear here as the jobs finish.', 'empty')); return; }
    const seeds = [...new Set(st.summary.jobs.map((r) => r.seed).filter((s) => s != null))];
    if (st.seed === null || !seeds.includes(st.seed)) st.seed = seeds.length ? seeds[0] : null;
    const pick = rows.filter((r) => st.seed === null || r.seed === st.seed);
    await Promise.all(pick.map(async (r) => {
      if (st.curves.has(r.job_id)) return;
      try { st.curves.set(r.job_id, await api.curve(r.job_id)); } catch { st.curves.set(r.job_id, null); }
    }));
    if (!st.alive) return;
    for (const p of st.plots.filter((p) => p.fig === 9)) p.destroy();
    st.plots = st.plots.filter((p) => p.fig !== 9);
    const seedSel = seeds.length > 1 ? h('select', { id: 'fig9-seed', onchange: () => { st.seed = JSON.parse(seedSel.value); renderFig9(); } },
      seeds.map((s) => h('option', { value: JSON.stringify(s), selected: s === st.seed }, `seed ${s}`))) : null;
    clear(fig9, seedSel ? h('p', { class: 'controls' }, h('label', { for: 'fig9-seed' }, 'Specimen '), seedSel) : null);
    const grid = h('div', { class: 'grid2' });
    fig9.append(grid);
    seriesOf(pick, axes()).forEach((s, i) => {
      const curves = [];
      const ser = [];
      for (const p of s.points) {
        for (const r of p.rows) {
          const c = st.curves.get(r.job_id);
          if (!c || !c.n) continue;
          curves.push({ x: c.strain_percent, y: c.stress_mpa });
          ser.push({ label: `α_q ${num(p.saturation)}`, color: saturationColor(p.saturation) });
        }
      }
      const box = h('div', { class: 'subplot' }, h('h3', null, `${String.fromCharCode(65 + i)}) ${s.label}`));
      grid.append(box);
      if (!curves.length) { box.append(note('No curve yet.', 'empty')); return; }
      const plot = linePlot(box, {
        label: `Stress sigma_y [MPa] against strain [%] for each saturation, ${s.label}`,
        xLabel: 'ε_y [%]', yLabel: 'σ_y [MPa]', series: ser, height: 300,
      }, joinCurves(curves));
      plot.fig = 9;
      st.plots.push(plot);
    });
  }

  let timer = null;
  const reload = () => { if (!timer) timer = setTimeout(() => { timer = null; load(); }, 800); };
  const off = live.subscribe((ev) => {
    // The service sends no study events: a job of this study that changed status is the news.
    if (ev.type === 'job' && String(ev.data.study_id) === String(id) && ev.data.status && ev.data.status !== 'running') reload();
  });
  const poll = setInterval(() => { if (st.study && ACTIVE.has(st.study.status)) load(); }, 3000);
  load();
  return () => { st.alive = false; off(); clearInterval(poll); clearTimeout(timer); for (const p of st.plots) p.destroy(); };
}
