// Bundles the front end into dist/ (or the folder given as the first argument): one
// minified ES module, one stylesheet (uPlot's included) and index.html. Nothing is loaded
// from a CDN at run time.
import * as esbuild from 'esbuild';
import { copyFile, mkdir, rm } from 'node:fs/promises';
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
const sizes = Object.entries(result.metafile.outputs)
  .filter(([f]) => !f.endsWith('.map'))
  .map(([f, o]) => `${f.split('/').pop()} ${(o.bytes / 1024).toFixed(1)} KiB`);
console.log(`web: built ${out} (${sizes.join(', ')})`);
