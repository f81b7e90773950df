// Small DOM helpers: h() builds elements, so pages read as a tree without a framework.

export function h(tag, attrs, ...children) {
  const el = document.createElement(tag);
  if (attrs) {
    for (const [k, v] of Object.entries(attrs)) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') el.className = v;
      else if (k === 'style' && typeof v === 'object') Object.assign(el.style, v);
      else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
      else if (k in el && typeof v !== 'string') el[k] = v;
      else el.setAttribute(k, v === true ? '' : String(v));
    }
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const c of children) {
    if (c === undefined || c === null || c === false) continue;
    if (Array.isArray(c)) append(el, c);
    else el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

export function clear(el, ...children) {
  el.replaceChildren();
  append(el, children);
  return el;
}

// A labelled status line for loading, empty and error states (role=status is announced).
export function note(text, kind = 'info') {
  return h('p', { class: `note note-${kind}`, role: kind === 'error' ? 'alert' : 'status' }, text);
}

export function progressBar(fraction, label) {
  const pct = Math.max(0, Math.min(1, Number(fraction) || 0)) * 100;
  const bar = h('div', {
    class: 'progress', role: 'progressbar', 'aria-valuemin': '0', 'aria-valuemax': '100',
    'aria-valuenow': pct.toFixed(0), 'aria-label': label || 'progress',
  }, h('div', { class: 'progress-fill', style: { width: `${pct}%` } }),
     h('span', { class: 'progress-text' }, `${pct.toFixed(0)} %`));
  return bar;
}

export function setProgress(bar, fraction) {
  const pct = Math.max(0, Math.min(1, Number(fraction) || 0)) * 100;
  bar.setAttribute('aria-valuenow', pct.toFixed(0));
  bar.querySelector('.progress-fill').style.width = `${pct}%`;
  bar.querySelector('.progress-text').textContent = `${pct.toFixed(0)} %`;
}

export function statusBadge(status, stalled = false, purged = false) {
  if (purged) return h('span', { class: `badge status-${status || 'unknown'} purged`, title: 'its result files were purged; the summary stays' }, `${status} · purged`);
  if (stalled) return h('span', { class: 'badge status-stalled', title: 'running, but its progress has not moved for a while' }, 'running · stalled');
  return h('span', { class: `badge status-${status || 'unknown'}` }, status || 'unknown');
}

export function section(title, figs, ...body) {
  const id = 'sec-' + title.toLowerCase().replace(/[^a-z0-9]+/g, '-');
  return h('section', { class: 'panel', 'aria-labelledby': id },
    h('h2', { id }, title, figs ? h('span', { class: 'figref' }, ` (${figs})`) : null),
    ...body);
}
