// Bundles the front end into dist/ (or the folder given as the first argument): one
// minified ES module, one stylesheet (uPlot's included) and index.html; and the API
// reference page (api-docs.html, served at /api/docs): Redoc's standalone bundle from
// node_modules/redoc and its start script. Nothing is loaded from a CDN at run time.
import * as esbuild from 'esbuild';
import { copyFile, mkdir, readFile, rm, writeFile } from 'node:fs/promises';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = resolve(process.argv[2] || resolve(here, 'dist'));

await rm(resolve(out, 'assets'), { recursive: true, force: true });
await mkdir(resolve(out, 'assets'), { recursive: true });
const result = await esbuild.build({
  entryPoints: { app: resolve(here, 'src/main.js') },
  outdir: resolve(out, 'assets'),
  bundle: true,
  format: 'esm',
  target: ['chrome100', 'firefox100', 'safari15'],
  minify: true,
  sourcemap: 'linked',
  legalComments: 'linked',
  metafile: true,
  logLevel: 'warning',
});
await copyFile(resolve(here, 'index.html'), resolve(out, 'index.html'));
await copyFile(resolve(here, 'api-docs.html'), resolve(out, 'api-docs.html'));
const redoc = resolve(here, 'node_modules/redoc/bundles');
// Redoc's sidebar badge draws its logo from cdn.redoc.ly, and has no option to leave it out:
// the image's address becomes an empty data URL (the badge hides the image that fails). A
// Redoc whose bundle no longer holds that address exactly once stops the build here.
const logo = 'https://cdn.redoc.ly/redoc/logo-mini.svg';
const redocText = await readFile(resolve(redoc, 'redoc.standalone.js'), 'utf8');
if (redocText.split(logo).length !== 2) throw new Error(`web: ${logo} is not in the Redoc bundle exactly once; check what else it loads`);
await writeFile(resolve(out, 'assets/redoc.standalone.js'), redocText.replace(logo, 'data:,'));
await copyFile(resolve(redoc, 'redoc.standalone.js.LICENSE.txt'), resolve(out, 'assets/redoc.standalone.js.LICENSE.txt'));
await copyFile(resolve(here, 'src/api_docs.js'), resolve(out, 'assets/api-docs.js'));
const sizes = Object.entries(result.metafile.outputs)
  .filter(([f]) => !f.endsWith('.map'))
  .map(([f, o]) => `${f.split('/').pop()} ${(o.bytes / 1024).toFixed(1)} KiB`);
console.log(`web: built ${out} (${sizes.join(', ')})`);
