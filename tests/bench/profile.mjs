// Where the browser's main thread goes (tools/bench profile): Chromium's sampling profiler over
// one phase of the editor on a benchmark model, self time summed per function. Function names
// need a wasm built with -DBL_WASM_PROFILING=ON (--profiling-funcs).
//   BL_E2E_URL=http://127.0.0.1:PORT/ node tests/bench/profile.mjs MODEL.brl PHASE [LEVEL]
// PHASE: open (open the file until drawn), level (switch to LEVEL until drawn), edits (20
// single-cube edits and their undos at LEVEL, each until drawn). The model is drawn as its
// bounding box, so that SwiftShader's raster stays out of the figures.
import path from 'node:path';
import { menu, openEditor } from '../e2e/helpers.mjs';

const [file, phase = 'edits', levelArg = '1'] = process.argv.slice(2);
if (!file) throw new Error('usage: profile.mjs MODEL.brl open|level|edits [LEVEL]');
const level = Number(levelArg);
const { browser, page } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, antialias: true });
await menu(page, 'menu.View', 'view.bbox');
await page.route('**/bench-models/model.brl', (route) => route.fulfill({ path: path.resolve(file) }));
await page.evaluate(() => { window.benchBytes = null; });
await page.evaluate(async () => {
  window.benchBytes = new Uint8Array(await (await fetch('bench-models/model.brl')).arrayBuffer());
});
const twoFrames = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
const cdp = await page.context().newCDPSession(page);
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
// Each until drawn: two frames, and more while a surface is built over several frames.
const open = () => page.evaluate(async () => {
  const two = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  window.bricklayer.open(window.benchBytes, 'model.brl');
  await two();
  while (window.bricklayer._debug().surfaceBuild.building || window.bricklayer._debug().surfaceBuild.uploading) await two();
});
const setLevel = (l) => page.evaluate(async (l) => {
  const two = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  window.bricklayer.run({ op: 'setSubdivLevel', level: l });
  await two();
  while (window.bricklayer._debug().surfaceBuild.building || window.bricklayer._debug().surfaceBuild.uploading) await two();
}, l);
if (phase !== 'open') await open();
if (phase === 'edits') await setLevel(level);
await cdp.send('Profiler.start');
const t0 = Date.now();
if (phase === 'open') await open();
else if (phase === 'level') await setLevel(level);
else {
  await page.evaluate(async () => {
    const two = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const box = window.bricklayer.stats().bbox.max.map((v) => Math.max(1, Math.floor(v)));
    let seed = 12345, done = 0;
    const rnd = (n) => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed % n; };
    for (let tries = 0; done < 20 && tries < 2000; ++tries) {
      if (!window.bricklayer.run({ op: 'addCube', x: rnd(box[0]), y: rnd(box[1]), z: rnd(box[2]) }).ok) continue;
      await two();
      window.bricklayer.undo();
      await two();
      ++done;
    }
  });
}
const wall = Date.now() - t0;
const { profile } = await cdp.send('Profiler.stop');
void twoFrames;
// Self time per function: samples x their time deltas, attributed to the sampled node.
const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const self = new Map();
for (let i = 0; i < profile.samples.length; ++i) {
  const n = byId.get(profile.samples[i]);
  const name = n.callFrame.functionName || `(${n.callFrame.url.split('/').pop() || 'program'})`;
  self.set(name, (self.get(name) || 0) + (profile.timeDeltas[i] || 0) / 1000);
}
const total = [...self.values()].reduce((a, b) => a + b, 0);
console.log(`${phase} of ${path.basename(file)}${phase === 'open' ? '' : ` at level ${level}`}: ${wall} ms wall, ${total.toFixed(0)} ms sampled`);
for (const [name, ms] of [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 25))
  console.log(`${ms.toFixed(1).padStart(9)} ms  ${(100 * ms / total).toFixed(1).padStart(5)} %  ${name.slice(0, 110)}`);
// Memory primitives are hot but say nothing alone: who called them (the nearest named caller).
const parent = new Map();
for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n);
const nameOf = (n) => n.callFrame.functionName || `(${n.callFrame.url.split('/').pop() || 'program'})`;
const primitives = /^(memset|_emscripten_memcpy_big|__memcpy|memcpy|memmove|dlmalloc|dlfree|sbrk|emscripten_resize_heap|wasm-to-js|js-to-wasm)$/;
const callers = new Map();
for (let i = 0; i < profile.samples.length; ++i) {
  let n = byId.get(profile.samples[i]);
  if (!primitives.test(nameOf(n))) continue;
  while (n && primitives.test(nameOf(n))) n = parent.get(n.id);
  const key = n ? nameOf(n) : '(root)';
  callers.set(key, (callers.get(key) || 0) + (profile.timeDeltas[i] || 0) / 1000);
}
if (callers.size) console.log('memory primitives (memset, memcpy, malloc) by caller:');
for (const [name, ms] of [...callers.entries()].sort((a, b) => b[1] - a[1]).slice(0, 10))
  console.log(`${ms.toFixed(1).padStart(9)} ms  ${name.slice(0, 120)}`);
await browser.close();
