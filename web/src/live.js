// Live updates: one EventSource on /api/v1/events shared by every page, and follow() for a
// page's own filtered stream (a calibration's). Listeners get normalised {type, id, data}
// events (adapt.event). The connection is reopened after an
// error with a growing delay; pages also refresh on a slow timer, so nothing depends on a
// single event arriving.
import { BASE } from './api.js';
import * as adapt from './adapt.js';

const listeners = new Set();
let source = null;
let retry = 1000;
let connected = false;

function dispatch(name, text) {
  const ev = adapt.event(name, text);
  if (!ev) return;
  for (const fn of listeners) fn(ev);
}

function open() {
  if (source || typeof EventSource === 'undefined') return;
  source = new EventSource(`${BASE}/events`);
  source.onopen = () => { connected = true; retry = 1000; setIndicator(true); };
  for (const n of adapt.EVENT_NAMES) source.addEventListener(n, (e) => dispatch(n, e.data));
  source.onerror = () => {
    connected = false;
    setIndicator(false);
    source.close();
    source = null;
    setTimeout(open, retry);
    retry = Math.min(retry * 2, 15000);
  };
}

function setIndicator(on) {
  const el = document.getElementById('live-indicator');
  if (!el) return;
  el.textContent = on ? 'live' : 'reconnecting…';
  el.className = on ? 'live on' : 'live off';
}

export function subscribe(fn) {
  listeners.add(fn);
  open();
  return () => listeners.delete(fn);
}

// A stream of its own: /api/v1/events?<query> (e.g. "calibration=3"); the service sends the
// current state first, then every change, and the browser reopens it after an error (with
// Last-Event-ID). Returns the function that closes it.
export function follow(query, fn) {
  if (typeof EventSource === 'undefined') return () => {};
  const own = new EventSource(`${BASE}/events?${query}`);
  for (const n of adapt.EVENT_NAMES) own.addEventListener(n, (e) => { const ev = adapt.event(n, e.data); if (ev) fn(ev); });
  return () => own.close();
}

export function isConnected() { return connected; }

// Opens the stream at start-up, so the header's indicator tells the truth on every page.
export function start() { open(); }
