// The REST client: one function per pinned route of /api/v1 (docs/API.md). Responses go
// through adapt.js, so a change of JSON shape is aligned there and nowhere else.
import * as adapt from './adapt.js';

export const BASE = '/api/v1';

// A refusal from the API: {"error": {"code", "message", "field"}} with a 4xx status.
export class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field || '';
  }
}

async function request(method, path, body) {
  const init = { method, headers: { Accept: 'application/json' } };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(BASE + path, init);
  } catch (e) {
    throw new ApiError(0, 'network', `The service did not answer (${e.message}).`, '');
  }
  const text = await res.text();
  let json = null;
  if (text) {
    try { json = JSON.parse(text); } catch { json = null; }
  }
  if (!res.ok) {
    const err = adapt.apiError(json);
    throw new ApiError(res.status, err.code || `http_${res.status}`,
      err.message || `${method} ${path} answered ${res.status} ${res.statusText}`, err.field);
  }
  return json;
}

export const api = {
  // The fields and the presets of one GET /parameters.
  parameterSet: async () => {
    const json = await request('GET', '/parameters');
    return { fields: adapt.parameterTable(json), presets: adapt.presetList(json) };
  },
  purgeJob: async (id) => adapt.job(await request('DELETE', `/jobs/${id}?purge=true`)),
  calibrationTable: async () => adapt.calibrationTable(await request('GET', '/parameters')),
  jobs: async () => adapt.jobList(await request('GET', '/jobs')),
  job: async (id) => adapt.job(await request('GET', `/jobs/${id}`)),
  createJob: async (params) => adapt.job(await request('POST', '/jobs', params)),
  cancelJob: (id) => request('DELETE', `/jobs/${id}`),
  curve: async (id) => adapt.curve(await request('GET', `/jobs/${id}/curve`)),
  snapshots: async (id) => adapt.snapshotList(await request('GET', `/jobs/${id}/snapshots`)),
  snapshot: async (id, name) =>
    adapt.snapshot(await request('GET', `/jobs/${id}/snapshots/${encodeURIComponent(name)}`)),
  forceNetwork: async (id) => adapt.forceNetwork(await request('GET', `/jobs/${id}/force_network`)),
  macroCrackBonds: async (id) => adapt.macroCrackBonds(await request('GET', `/jobs/${id}/breaks`)),
  studies: async () => adapt.studyList(await request('GET', '/studies')),
  study: async (id) => adapt.study(await request('GET', `/studies/${id}`)),
  studySummary: async (id) => adapt.studySummary(await request('GET', `/studies/${id}/summary`)),
  createStudy: async (body) => adapt.study(await request('POST', '/studies', body)),
  cancelStudy: (id) => request('DELETE', `/studies/${id}`),
  calibrations: async () => adapt.calibrationList(await request('GET', '/calibrations')),
  calibration: async (id) => adapt.calibration(await request('GET', `/calibrations/${id}`)),
  createCalibration: async (body) => adapt.calibration(await request('POST', '/calibrations', body)),
  cancelCalibration: (id) => request('DELETE', `/calibrations/${id}`),
  reproductions: async () => adapt.reproductionList(await request('GET', '/reproductions')),
  reproduction: async (id) => adapt.reproduction(await request('GET', `/reproductions/${id}`)),
  createReproduction: async (body) => adapt.reproduction(await request('POST', '/reproductions', body)),
};

export const downloads = {
  curveCsv: (id) => `${BASE}/jobs/${id}/curve?format=csv`,
  curveJson: (id) => `${BASE}/jobs/${id}/curve`,
  breaks: (id) => `${BASE}/jobs/${id}/breaks`,
  resultH5: (id) => `${BASE}/jobs/${id}/result.h5`,
  studySummary: (id) => `${BASE}/studies/${id}/summary`,
  studySummaryCsv: (id) => `${BASE}/studies/${id}/summary?format=csv`,
  reproductionReport: (id) => `${BASE}/reproductions/${id}/report.html`,
};
