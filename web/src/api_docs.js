// The API reference page (/api/docs, api-docs.html): Redoc, bundled from node_modules at
// build time, draws the served OpenAPI document with each operation's curl and Python
// examples (x-codeSamples). Nothing is loaded from the internet: system fonts only.
/* global Redoc */
const root = document.getElementById('redoc');
Redoc.init(root.dataset.spec, {
  hideHostname: false,
  expandResponses: '200,201',
  jsonSampleExpandLevel: 2,
  sortTagsAlphabetically: false,
  theme: { typography: { fontFamily: 'system-ui, sans-serif', headings: { fontFamily: 'system-ui, sans-serif' },
    code: { fontFamily: 'ui-monospace, monospace' } } },
}, root, (err) => { if (err) root.textContent = `Could not draw the API reference: ${err.message || err}`; });
