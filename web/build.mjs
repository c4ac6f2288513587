// Bundles the viewer (src/main.js and what it imports, three.js included) into one script
// for the olp binary: node build.mjs OUTFILE. The bundle defines the global OlpViewer
// (createView and the report page's glue) and is ASCII, so the C++ side can inline it.
import { build } from 'esbuild';

const outfile = process.argv[2];
if (!outfile) {
  console.error('usage: node build.mjs OUTFILE');
  process.exit(2);
}
await build({
  entryPoints: [new URL('./src/main.js', import.meta.url).pathname],
  bundle: true,
  minify: true,
  format: 'iife',
  globalName: 'OlpViewer',
  target: ['es2020'],
  charset: 'ascii',
  legalComments: 'eof',
  loader: { '.css': 'text' },
  outfile,
  logLevel: 'warning',
});
