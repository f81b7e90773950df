// The job page's header: status, progress, cancel and purge (a finished job's result files,
// after a confirmation), the error, the summary (cards and the
// collapsed table of all figures), the parameters and the downloads.
import { downloads } from '../../api.js';
import { h, clear, note, progressBar, setProgress, statusBadge } from '../../dom.js';
import { num, int, duration, time } from '../../format.js';
import { summaryCards, allFigures } from '../../summary.js';

export const ACTIVE = new Set(['queued', 'running']);
export const isWet = (j) => Number(j.params.saturation) > 0;
// The test a tension-kind job ran (issue 22): its `test` field, tension when unset.
export const testOf = (j) => (j.kind === 'tension' ? (j.params.test || 'tension') : j.kind);

// Fills `head` for job j; onCancel() and onPurge() are called by the cancel and purge
// buttons. Returns {update(job), showError(node)}.
export function jobHead(head, j, onCancel, onPurge) {
  const bar = progressBar(j.progress.fraction, `progress of job ${j.id}`);
  const facts = h('p', { class: 'facts', 'aria-live': 'polite' });
  const errBox = h('div');
  const cancelBtn = h('button', { type: 'button', id: 'cancel-job', onclick: async () => {
    cancelBtn.disabled = true;
    await onCancel();
    cancelBtn.disabled = false;
  } }, 'Cancel job');
  const purgeBtn = h('button', { type: 'button', id: 'purge-job', title: 'delete the result files; the summary stays', onclick: async () => {
    if (!window.confirm(`Purge job #${j.id}? Its result files (curve, snapshots, HDF5) are deleted; its summary stays.`)) return;
    purgeBtn.disabled = true;
    await onPurge();
    purgeBtn.disabled = false;
  } }, 'Purge results');
  const purgedNote = h('div', { id: 'purged-note' });
  const summaryBox = h('div', { class: 'summary' });
  const downloadsBox = j.kind !== 'tension' ? h('p') : h('p', { class: 'downloads', id: 'downloads' }, 'Downloads: ',
    h('a', { href: downloads.curveCsv(j.id), download: `job-${j.id}-curve.csv` }, 'curve (CSV)'), ' · ',
    h('a', { href: downloads.curveJson(j.id), download: `job-${j.id}-curve.json` }, 'curve (JSON)'), ' · ',
    h('a', { href: downloads.breaks(j.id), download: `job-${j.id}-breaks.json` }, 'bond breaks (JSON)'), ' · ',
    h('a', { href: downloads.resultH5(j.id), download: `job-${j.id}.h5` }, 'result (HDF5)'));
  const status = h('span', { id: 'job-status' });
  clear(head,
    h('div', { class: 'status-line' }, status, ' ',
      h('span', { class: 'kind', 'data-test': testOf(j) }, `${testOf(j)}, ${isWet(j) ? `wet (saturation ${num(j.params.saturation)})` : 'dry'}, strain rate ${num(j.params.strain_rate_per_s)} 1/s, seed ${j.params.seed ?? '–'}`),
      j.study_id != null ? h('span', null, ' · part of ', h('a', { href: `#/studies/${j.study_id}` }, `study #${j.study_id}`)) : null,
      j.reused_from != null ? h('span', null, ' · result reused from ', h('a', { href: `#/jobs/${j.reused_from}` }, `job #${j.reused_from}`)) : null,
      j.continues_job != null ? h('span', null, ' · continues ', h('a', { href: `#/jobs/${j.continues_job}` }, `job #${j.continues_job}`)) : null),
    h('div', { class: 'progress-line' }, bar, facts, cancelBtn, purgeBtn),
    purgedNote,
    errBox,
    summaryBox,
    h('details', { class: 'params' }, h('summary', null, 'Parameters of this job'), paramsTable(j.params)),
    downloadsBox);

  function update(job) {
    const p = job.progress;
    setProgress(bar, job.status === 'succeeded' ? 1 : p.fraction);
    clear(status, statusBadge(job.status, job.stalled, job.purged));
    // A finished job's figures are in its summary; its last progress report may be stale.
    const showProgress = ACTIVE.has(job.status) || !job.summary;
    facts.textContent = [
      showProgress ? `strain ${num(p.strain_percent, 4)} %` : null,
      showProgress ? `stress ${num(p.stress_mpa, 4)} MPa` : null,
      showProgress && p.steps != null ? `${int(p.steps)} steps` : null,
      ACTIVE.has(job.status) && p.steps_per_s ? `${int(p.steps_per_s)} steps/s` : null,
      job.status === 'running' && p.eta_s ? `about ${duration(p.eta_s)} left` : null,
      // An interrupted run continued its checkpoint instead of starting again.
      job.resumed_from_step != null ? `resumed from step ${int(job.resumed_from_step)}${job.resumes > 1 ? ` (${job.resumes} times)` : ''}` : null,
      job.finished_at ? `finished ${time(job.finished_at)}` : job.started_at ? `started ${time(job.started_at)}` : `submitted ${time(job.created_at)}`,
    ].filter(Boolean).join(' · ');
    cancelBtn.hidden = !ACTIVE.has(job.status);
    purgeBtn.hidden = ACTIVE.has(job.status) || job.purged || !onPurge;
    downloadsBox.hidden = job.purged;
    clear(purgedNote, job.purged ? note(`Purged${job.purged_at ? ` ${time(job.purged_at)}` : ''}: the result files were deleted; the summary below stays. Submit the same parameters with recompute to run it again.`, 'empty') : null);
    clear(errBox, job.error ? note(`${job.status === 'cancelled' ? 'Cancelled' : 'Failed'}: ${job.error}`, 'error') : null);
    clear(summaryBox, summaryView(job));
  }
  update(j);
  return { update, showError: (node) => clear(errBox, node) };
}

function summaryView(job) {
  const s = job.summary;
  if (!s) return ACTIVE.has(job.status) ? null : note('No summary figures for this job.', 'empty');
  const all = allFigures(s);
  return [
    h('dl', { class: 'figures', id: 'summary' },
      summaryCards(s, isWet(job)).map((c) => h('div', { 'data-key': c.key }, h('dt', null, c.label), h('dd', null, c.text)))),
    h('details', { class: 'all-figures', id: 'all-figures' },
      h('summary', null, `All figures (${all.length})`),
      h('table', { class: 'data compact' },
        h('thead', null, h('tr', null, h('th', { scope: 'col' }, 'Key'), h('th', { scope: 'col' }, 'Figure'), h('th', { scope: 'col' }, 'Value'))),
        h('tbody', null, all.map((f) => h('tr', { 'data-key': f.key },
          h('td', null, h('code', null, f.key)), h('td', null, f.label), h('td', { class: 'num' }, f.text)))))),
  ];
}

function paramsTable(params) {
  const rows = Object.entries(params);
  if (!rows.length) return note('No parameters recorded.', 'empty');
  return h('table', { class: 'data compact' },
    h('thead', null, h('tr', null, h('th', { scope: 'col' }, 'Field'), h('th', { scope: 'col' }, 'Value'))),
    h('tbody', null, rows.map(([k, v]) => h('tr', null, h('td', null, h('code', null, k)), h('td', { class: 'num' }, typeof v === 'number' ? String(v) : JSON.stringify(v))))));
}
