// Reproduction pages: the list (#/reproductions) with the buttons that start a quick or a
// full reproduction of the paper, and one reproduction (#/reproductions/{id}): progress
// while its jobs run, every row with the paper's figure beside ours and its verdict, each
// row linking to its jobs, and the link to the self-contained HTML report.
import { api, downloads } from '../api.js';
import { h, clear, note, progressBar, setProgress, statusBadge, section } from '../dom.js';
import { num, time } from '../format.js';
import * as live from '../live.js';

const VERDICTS = ['agrees', 'differs', 'pending', 'not_run', 'no_result'];

function verdictBadge(v) {
  return h('span', { class: `badge verdict-${v}` }, v.replace('_', ' '));
}

function verdictCounts(r) {
  return h('span', { class: 'verdict-counts' },
    VERDICTS.filter((v) => r.verdicts[v]).map((v) => [verdictBadge(v), ` ${r.verdicts[v]} `]));
}

// The buttons that start a reproduction; on success the page of the new one opens.
function startButtons(msg) {
  const start = (quick) => async (e) => {
    const b = e.currentTarget;
    b.disabled = true;
    msg.textContent = '';
    try {
      const r = await api.createReproduction({ quick });
      location.hash = `#/reproductions/${r.id}`;
    } catch (err) {
      msg.textContent = `Not started: ${err.message}`;
      b.disabled = false;
    }
  };
  return h('p', { class: 'actions' },
    h('button', { type: 'button', class: 'primary', id: 'new-reproduction-quick', onclick: start(true) }, 'New reproduction (quick)'),
    ' ',
    h('button', { type: 'button', id: 'new-reproduction-full', onclick: start(false) }, 'New reproduction (full)'));
}

export function reproductionsPage(root) {
  const msg = h('p', { 'aria-live': 'polite', id: 'reproduction-message' });
  const list = h('div', { id: 'reproduction-list' }, note('Loading…'));
  clear(root, h('h1', { tabindex: '-1' }, 'Reproductions of the paper'),
    h('p', null, 'The paper’s cases (dry and wet over the saturation series, both strain rates, the halved viscosity, ' +
      'the permeability) run as ordinary studies, each figure beside the paper’s with a verdict. ' +
      'Quick: 25 × 25 mm specimens at 1.0 1/s, one seed, a smoke check of a minute or two. ' +
      'Full: the paper’s 50 × 50 mm specimen, both rates, seeds 1-3 (hours on a small machine).'),
    startButtons(msg), msg, section('Reproductions', null, list));
  let alive = true;
  async function load() {
    let items;
    try { items = await api.reproductions(); } catch (e) { clear(list, note(`Could not load the reproductions: ${e.message}`, 'error')); return; }
    if (!alive) return;
    if (!items.length) { clear(list, note('No reproduction yet: start one above.', 'empty')); return; }
    clear(list, h('table', { class: 'data', id: 'reproductions-table' },
      h('thead', null, h('tr', null, ['Reproduction', 'Status', 'Jobs', 'Verdicts', 'Seeds', 'Created', 'Report']
        .map((t) => h('th', { scope: 'col' }, t)))),
      h('tbody', null, items.map((r) => h('tr', { 'data-reproduction': r.id },
        h('td', null, h('a', { href: `#/reproductions/${r.id}` }, `#${r.id} ${r.quick ? 'quick' : 'full'}`)),
        h('td', null, statusBadge(r.status)),
        h('td', { class: 'num' }, `${r.progress.jobs_done}/${r.progress.jobs_total}`),
        h('td', null, verdictCounts(r)),
        h('td', null, r.seeds.join(', ')),
        h('td', null, time(r.created_at)),
        h('td', null, h('a', { href: downloads.reproductionReport(r.id) }, 'report.html')))))));
  }
  const poll = setInterval(load, 3000);
  load();
  return () => { alive = false; clearInterval(poll); };
}

function oursText(row) {
  const o = row.ours;
  if (!o) return '–';
  if (row.quantity === 'single macro-crack') return `${num(o.mean * 100, 3)} % of seeds`;
  return `${num(o.mean, 4)}${o.n > 1 ? ` ± ${num(o.std, 2)}` : ''} ${row.unit}`;
}

function seedsText(row) {
  if (!row.ours) return '';
  const yesNo = row.quantity === 'single macro-crack';
  return row.ours.values.map((v) => `seed ${v.seed}: ${yesNo ? (v.value > 0.5 ? 'yes' : 'no') : num(v.value, 4)}`).join(', ');
}

export function reproductionPage(root, id) {
  const head = h('div', { id: 'reproduction-head' }, note('Loading…'));
  const rows = h('div', { id: 'reproduction-rows' });
  clear(root, h('h1', { tabindex: '-1' }, `Reproduction #${id}`), head,
    section('The paper’s figures beside ours', null, rows));
  const st = { alive: true, rep: null };
  let bar, facts, status;

  function renderHead(r) {
    bar = progressBar(r.progress.fraction, `progress of reproduction ${id}`);
    facts = h('p', { class: 'facts', 'aria-live': 'polite', id: 'reproduction-facts' });
    status = h('span', { id: 'reproduction-status' });
    const studies = Object.entries(r.studies).map(([name, sid], i) => [i ? ', ' : '', `${name}: `, h('a', { href: `#/studies/${sid}` }, `study #${sid}`)]);
    const msg = h('p', { 'aria-live': 'polite' });
    clear(head,
      h('div', { class: 'status-line' }, status, ` ${r.quick ? 'quick' : 'full'} reproduction, seeds ${r.seeds.join(', ')}, created ${time(r.created_at)}`),
      h('div', { class: 'progress-line' }, bar, facts),
      h('p', null, h('a', { href: downloads.reproductionReport(id), id: 'reproduction-report', class: 'button' }, 'Open the HTML report'),
        ' (one self-contained file: figures, rows, verdicts; saves and prints offline)'),
      h('p', null, 'Studies: ', studies),
      h('p', { id: 'reproduction-solver' }, 'Solver of this build: ', h('code', null, r.solver.solver_id || '–'),
        ` (${r.solver.code_version || '–'}); the jobs ran with `, h('code', null, (r.solver.job_solver_ids || []).join(', ') || '–'), '.'),
      h('p', { class: 'hint' }, `Verdict rule: ${r.verdict_rule}`),
      startButtons(msg), msg);
  }

  function updateHead(r) {
    setProgress(bar, r.progress.fraction);
    clear(status, statusBadge(r.status));
    clear(facts, `${r.progress.jobs_done} of ${r.progress.jobs_total} jobs done `, verdictCounts(r));
  }

  // The rows that ran first; those whose case this reproduction has not (not_run) last.
  function renderRows(r) {
    const ordered = [...r.rows.filter((row) => row.verdict !== 'not_run'), ...r.rows.filter((row) => row.verdict === 'not_run')];
    clear(rows, h('table', { class: 'data', id: 'reproduction-table' },
      h('thead', null, h('tr', null, ['Figure', 'Case', 'Paper', 'Ours (mean ± sd over seeds)', 'Difference', 'Verdict', 'Jobs']
        .map((t) => h('th', { scope: 'col' }, t)))),
      h('tbody', null, ordered.map((row) => h('tr', { 'data-row': row.id, class: `row-${row.verdict}` },
        h('td', null, row.figure, h('br'), h('small', null, row.quantity)),
        h('td', null, row.case_text),
        h('td', null, row.paper.text || '–', h('br'), h('small', null, row.paper.source || '')),
        h('td', null, oursText(row), h('br'), h('small', null, seedsText(row))),
        h('td', null, row.difference_text, h('br'), h('small', null, row.rule)),
        h('td', null, verdictBadge(row.verdict)),
        h('td', null, row.job_ids.length ? row.job_ids.map((j, i) => [i ? ' ' : '', h('a', { href: `#/jobs/${j}` }, `#${j}`)]) : '–'))))));
  }

  async function load() {
    let r;
    try { r = await api.reproduction(id); } catch (e) {
      clear(head, e.status === 404 ? note(`There is no reproduction #${id}.`, 'error') : note(`Could not load the reproduction: ${e.message}`, 'error'));
      return;
    }
    if (!st.alive) return;
    const changed = !st.rep || JSON.stringify(st.rep.rows) !== JSON.stringify(r.rows);
    if (!st.rep) renderHead(r);
    st.rep = r;
    updateHead(r);
    if (changed) renderRows(r);
  }

  let timer = null;
  const reload = () => { if (!timer) timer = setTimeout(() => { timer = null; load(); }, 500); };
  const off = live.subscribe((ev) => { if (ev.type === 'job' && ev.data.status && ev.data.status !== 'running') reload(); });
  const poll = setInterval(() => { if (st.rep && (st.rep.status === 'running' || st.rep.status === 'queued')) load(); }, 2000);
  load();
  return () => { st.alive = false; off(); clearInterval(poll); clearTimeout(timer); };
}
