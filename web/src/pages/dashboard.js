// Dashboard: every job, study and calibration with status and live progress (Server-Sent
// Events, with a slow refresh behind them), filters, cancel, and purge of a finished job
// (after a confirmation; a purged job shows as such).
import { api } from '../api.js';
import { h, clear, note, progressBar, setProgress, statusBadge } from '../dom.js';
import { num, time } from '../format.js';
import * as live from '../live.js';
import * as adapt from '../adapt.js';

const ACTIVE = new Set(['queued', 'running']);

export function dashboard(root) {
  const state = { jobs: new Map(), studies: new Map(), filter: { status: 'all', kind: 'all', text: '', study: 'all' } };
  const jobBody = h('tbody');
  const studyBody = h('tbody');
  const jobNote = h('div');
  const studyNote = h('div');
  const calibrationBody = h('tbody');
  const calibrationNote = h('div');
  const rowsById = new Map();
  let loaded = false;

  const statusSel = h('select', { id: 'filter-status', onchange: () => { state.filter.status = statusSel.value; renderJobs(); } },
    ['all', 'active', 'queued', 'running', 'succeeded', 'failed', 'cancelled'].map((s) => h('option', { value: s }, s)));
  const kindSel = h('select', { id: 'filter-kind', onchange: () => { state.filter.kind = kindSel.value; renderJobs(); } },
    ['all', 'tension', 'permeability'].map((s) => h('option', { value: s }, s)));
  const studySel = h('select', { id: 'filter-study', onchange: () => { state.filter.study = studySel.value; renderJobs(); } },
    h('option', { value: 'all' }, 'all'), h('option', { value: 'none' }, 'no study'));
  const textIn = h('input', { id: 'filter-text', type: 'search', placeholder: 'id, status, parameter…',
    oninput: () => { state.filter.text = textIn.value.trim().toLowerCase(); renderJobs(); } });

  clear(root,
    h('h1', { tabindex: '-1' }, 'Dashboard'),
    h('p', { class: 'actions' },
      h('a', { class: 'button primary', href: '#/jobs/new' }, 'New job'),
      h('a', { class: 'button', href: '#/studies/new' }, 'New study'),
      h('a', { class: 'button', href: '#/calibrations/new' }, 'New calibration')),
    h('section', { class: 'panel', 'aria-labelledby': 'studies-h' },
      h('h2', { id: 'studies-h' }, 'Studies'),
      studyNote,
      h('table', { class: 'data', id: 'studies-table' },
        h('caption', { class: 'visually-hidden' }, 'Parameter studies'),
        h('thead', null, h('tr', null, ['Study', 'Status', 'Jobs', 'Progress', 'Swept', 'Created', ''].map((t) => h('th', { scope: 'col' }, t)))),
        studyBody)),
    h('section', { class: 'panel', 'aria-labelledby': 'calibrations-h' },
      h('h2', { id: 'calibrations-h' }, 'Calibrations'),
      calibrationNote,
      h('table', { class: 'data', id: 'calibrations-table' },
        h('caption', { class: 'visually-hidden' }, 'Calibrations'),
        h('thead', null, h('tr', null, ['Calibration', 'Status', 'Iteration', 'Free', 'Targets', 'Created'].map((t) => h('th', { scope: 'col' }, t)))),
        calibrationBody)),
    h('section', { class: 'panel', 'aria-labelledby': 'jobs-h' },
      h('h2', { id: 'jobs-h' }, 'Jobs'),
      h('div', { class: 'filters', role: 'group', 'aria-label': 'Filter jobs' },
        h('label', { for: 'filter-status' }, 'Status'), statusSel,
        h('label', { for: 'filter-kind' }, 'Kind'), kindSel,
        h('label', { for: 'filter-study' }, 'Study'), studySel,
        h('label', { for: 'filter-text' }, 'Search'), textIn),
      jobNote,
      h('table', { class: 'data', id: 'jobs-table' },
        h('caption', { class: 'visually-hidden' }, 'Jobs'),
        h('thead', null, h('tr', null, ['Job', 'Kind', 'Status', 'Progress', 'Strain [%]', 'Stress [MPa]', 'fₜ [MPa]', 'Saturation', 'Rate [1/s]', 'Study', 'Created', ''].map((t) => h('th', { scope: 'col' }, t)))),
        jobBody)));

  function matches(j) {
    const f = state.filter;
    if (f.status === 'active' ? !ACTIVE.has(j.status) : f.status !== 'all' && j.status !== f.status) return false;
    if (f.kind !== 'all' && j.kind !== f.kind) return false;
    if (f.study === 'none' ? j.study_id != null : f.study !== 'all' && String(j.study_id) !== f.study) return false;
    if (f.text) {
      const hay = `#${j.id} ${j.id} ${j.status} ${j.kind} study ${j.study_id ?? ''} ${JSON.stringify(j.params)}`.toLowerCase();
      if (!hay.includes(f.text)) return false;
    }
    return true;
  }

  function jobRow(j) {
    const bar = progressBar(j.progress.fraction, `progress of job ${j.id}`);
    const cancel = ACTIVE.has(j.status)
      ? h('button', { type: 'button', class: 'small', 'aria-label': `Cancel job ${j.id}`, onclick: () => cancelJob(j.id, cancel) }, 'Cancel')
      : j.purged ? null
        : h('button', { type: 'button', class: 'small', 'aria-label': `Purge job ${j.id}`, title: 'delete its result files; the summary stays', onclick: () => purgeJob(j.id, cancel) }, 'Purge');
    const tr = h('tr', { 'data-job': j.id },
      h('td', null, h('a', { href: `#/jobs/${j.id}` }, `#${j.id}`)),
      h('td', null, j.kind),
      h('td', { class: 'status-cell' }, statusBadge(j.status, j.stalled, j.purged)),
      h('td', null, bar),
      h('td', { class: 'num strain' }, live_(j, 'strain_percent')),
      h('td', { class: 'num stress' }, live_(j, 'stress_mpa')),
      h('td', { class: 'num' }, num(j.summary?.tensile_strength_mpa, 4)),
      h('td', { class: 'num' }, num(j.params.saturation ?? 0, 3)),
      h('td', { class: 'num' }, num(j.params.strain_rate_per_s, 3)),
      h('td', null, j.study_id != null ? h('a', { href: `#/studies/${j.study_id}` }, `#${j.study_id}`) : '–'),
      h('td', null, time(j.created_at)),
      h('td', null, cancel));
    tr._bar = bar;
    return tr;
  }

  function renderJobs() {
    const list = [...state.jobs.values()].sort((a, b) => Number(b.id) - Number(a.id)).filter(matches);
    rowsById.clear();
    clear(jobBody, list.map((j) => { const tr = jobRow(j); rowsById.set(String(j.id), tr); return tr; }));
    clear(jobNote, !state.jobs.size ? note('No jobs yet. Submit one with “New job”.', 'empty')
      : !list.length ? note('No job matches the filters.', 'empty') : null);
  }

  function renderStudies() {
    const list = [...state.studies.values()].sort((a, b) => Number(b.id) - Number(a.id));
    const ids = new Set(list.map((s) => String(s.id)));
    const cur = studySel.value;
    clear(studySel, h('option', { value: 'all' }, 'all'), h('option', { value: 'none' }, 'no study'),
      list.map((s) => h('option', { value: String(s.id) }, `#${s.id}`)));
    studySel.value = ids.has(cur) || cur === 'none' ? cur : 'all';
    clear(studyBody, list.map((s) => {
      const done = s.counts.succeeded + s.counts.failed + s.counts.cancelled;
      return h('tr', { 'data-study': s.id },
        h('td', null, h('a', { href: `#/studies/${s.id}` }, `#${s.id}`)),
        h('td', null, statusBadge(s.status)),
        h('td', { class: 'num' }, `${done} / ${s.job_count}`),
        h('td', null, progressBar(s.fraction, `progress of study ${s.id}`)),
        h('td', null, Object.entries(s.sweep).map(([k, v]) => `${k}: ${Array.isArray(v) ? v.join(', ') : v}`).join('; ') || '–'),
        h('td', null, time(s.created_at)),
        h('td', null, ACTIVE.has(s.status)
          ? h('button', { type: 'button', class: 'small', 'aria-label': `Cancel study ${s.id}`, onclick: (e) => cancelStudy(s.id, e.target) }, 'Cancel')
          : null));
    }));
    clear(studyNote, list.length ? null : note('No studies yet. Start one with “New study”.', 'empty'));
  }

  function renderCalibrations(list) {
    clear(calibrationBody, [...list].sort((a, b) => Number(b.id) - Number(a.id)).map((c) => h('tr', { 'data-calibration': c.id },
      h('td', null, h('a', { href: `#/calibrations/${c.id}` }, `#${c.id}`)),
      h('td', null, statusBadge(c.status), c.stop_reason ? ` ${c.stop_reason}` : ''),
      h('td', { class: 'num' }, `${c.progress.iteration} / ${c.max_iterations}`),
      h('td', null, c.free.join(', ')),
      h('td', null, Object.entries(c.targets).map(([k, v]) => `${k} ${v}`).join('; ')),
      h('td', null, time(c.created_at)))));
    clear(calibrationNote, list.length ? null : note('No calibrations yet. Start one with “New calibration”.', 'empty'));
  }

  async function cancelJob(id, btn) {
    btn.disabled = true;
    try { await api.cancelJob(id); await refreshJob(id); } catch (e) { clear(jobNote, note(`Cancel failed: ${e.message}`, 'error')); btn.disabled = false; }
  }
  async function purgeJob(id, btn) {
    if (!window.confirm(`Purge job #${id}? Its result files are deleted; its summary stays.`)) return;
    btn.disabled = true;
    try { await api.purgeJob(id); await refreshJob(id); } catch (e) { clear(jobNote, note(`Purge failed: ${e.message}`, 'error')); btn.disabled = false; }
  }
  async function cancelStudy(id, btn) {
    btn.disabled = true;
    try { await api.cancelStudy(id); await load(); } catch (e) { clear(studyNote, note(`Cancel failed: ${e.message}`, 'error')); btn.disabled = false; }
  }

  async function refreshJob(id) {
    const j = await api.job(id);
    state.jobs.set(String(j.id), j);
    renderJobs();
  }

  async function load() {
    try {
      const [jobs, studies, calibrations] = await Promise.all([api.jobs(), api.studies().catch(() => []),
        api.calibrations().catch(() => [])]);
      renderCalibrations(calibrations);
      // Rebuild the tables only when a job or study appeared or changed state; otherwise
      // patch the numbers in place, so focus and scroll stay where the reader left them.
      const sig = (m) => [...m.values()].map((x) => `${x.id}:${x.status}${x.purged ? ":purged" : ""}`).join(',');
      const oldSig = sig(state.jobs) + '|' + sig(state.studies);
      state.jobs = new Map(jobs.map((j) => [String(j.id), j]));
      state.studies = new Map(studies.map((s) => [String(s.id), s]));
      if (sig(state.jobs) + '|' + sig(state.studies) !== oldSig || !loaded) {
        renderStudies();
        renderJobs();
        loaded = true;
      } else {
        for (const j of state.jobs.values()) patchRow(j);
        for (const s of state.studies.values()) {
          const bar = studyBody.querySelector(`tr[data-study="${s.id}"] [role="progressbar"]`);
          if (bar) setProgress(bar, s.fraction);
        }
      }
    } catch (e) {
      clear(jobNote, note(`Could not load the jobs: ${e.message}`, 'error'));
    }
  }

  // A live event patches the job's row in place; an unknown job or a status change
  // reloads the lists (studies count their jobs' states).
  let reloadTimer = null;
  const scheduleReload = () => { if (!reloadTimer) reloadTimer = setTimeout(() => { reloadTimer = null; load(); }, 400); };
  const off = live.subscribe((ev) => {
    if (ev.type !== 'job') { scheduleReload(); return; }
    const id = String(ev.id);
    const old = state.jobs.get(id);
    if (!old) { scheduleReload(); return; }
    const merged = adapt.job({ ...rawOf(old), ...ev.data, progress: { ...old.progress, ...(ev.data.progress || {}) } });
    state.jobs.set(id, merged);
    if (merged.status !== old.status || !rowsById.get(id)) { scheduleReload(); return; }
    patchRow(merged);
  });

  function patchRow(j) {
    const tr = rowsById.get(String(j.id));
    if (!tr) return;
    setProgress(tr._bar, j.progress.fraction);
    tr.querySelector('.strain').textContent = live_(j, 'strain_percent');
    tr.querySelector('.stress').textContent = live_(j, 'stress_mpa');
  }
  const timer = setInterval(() => {
    const active = [...state.jobs.values()].some((j) => ACTIVE.has(j.status));
    if (active || !live.isConnected()) load();
  }, 5000);

  load();
  return () => { off(); clearInterval(timer); clearTimeout(reloadTimer); };
}

// Strain and stress of the latest progress report, for jobs that are still going.
function live_(j, key) {
  return ACTIVE.has(j.status) ? num(j.progress[key], 3) : '–';
}

function rawOf(j) {
  return { ...j, progress: { ...j.progress } };
}
