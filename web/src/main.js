// Entry point: the hash router. Each page is a function (root, ...params) -> cleanup.
import './style.css';
import { h, clear, note } from './dom.js';
import { dashboard } from './pages/dashboard.js';
import { newJob } from './pages/new_job.js';
import { newStudy } from './pages/new_study.js';
import { jobPage } from './pages/job.js';
import { studyPage } from './pages/study.js';
import { newCalibration } from './pages/new_calibration.js';
import { calibrationPage } from './pages/calibration.js';
import { reproductionsPage, reproductionPage } from './pages/reproduction.js';
import { CrackViewer } from './views/crack_viewer.js';
import * as live from './live.js';

const routes = [
  [/^#?\/?$/, dashboard, 'Dashboard'],
  [/^#\/jobs\/new\/?$/, newJob, 'New job'],
  [/^#\/studies\/new\/?$/, newStudy, 'New study'],
  [/^#\/jobs\/(\d+)\/?$/, jobPage, 'Job'],
  [/^#\/studies\/(\d+)\/?$/, studyPage, 'Study'],
  [/^#\/calibrations\/new\/?$/, newCalibration, 'New calibration'],
  [/^#\/calibrations\/(\d+)\/?$/, calibrationPage, 'Calibration'],
  [/^#\/reproductions\/?$/, reproductionsPage, 'Reproductions'],
  [/^#\/reproductions\/(\d+)\/?$/, reproductionPage, 'Reproduction'],
];

let cleanup = null;

function route() {
  const root = document.getElementById('app');
  if (cleanup) { cleanup(); cleanup = null; }
  const hash = location.hash || '#/';
  for (const [re, page, title] of routes) {
    const m = re.exec(hash);
    if (!m) continue;
    document.title = `${title}${m[1] ? ` #${m[1]}` : ''} · PoroDEM`;
    markNav(hash);
    cleanup = page(root, ...m.slice(1)) || null;
    const h1 = root.querySelector('h1');
    if (h1 && document.activeElement === document.body) h1.focus({ preventScroll: true });
    return;
  }
  document.title = 'Not found · PoroDEM';
  clear(root, h('h1', null, 'Page not found'), note(`Nothing at ${hash}.`, 'error'), h('p', null, h('a', { href: '#/' }, 'Back to the dashboard')));
}

function markNav(hash) {
  for (const a of document.querySelectorAll('nav a')) {
    const target = a.getAttribute('href');
    if (target === hash || (target === '#/' && (hash === '#/' || hash === '#'))) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
}

// The crack viewer class, for the browser test's 100,000-particle timing.
window.PoroDEM = { CrackViewer };

// The skip link must not change the hash (the router owns it).
document.querySelector('.skip')?.addEventListener('click', (e) => { e.preventDefault(); document.getElementById('app').focus(); });

window.addEventListener('hashchange', () => {
  live.start();
route();
  document.querySelector('#app h1')?.focus({ preventScroll: true });
});
live.start();
route();
