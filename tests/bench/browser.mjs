// The editor's pipeline measured in the browser (tools/bench browser): headless Chromium opens
// the benchmark models as a user would (bricklayer.open, like a dropped file), shows them at
// levels 1 and 2 (the 100k-cube ones at level 1), and makes 20 single-cube edits (add, then undo)
// through the JS API. First, the 100k-cube sponge opened at level 1 in fresh pages.
// Per edit it prints the median main-thread time of the call itself (the command: cubes, shell,
// live surface) and of the frame's sync (GPU buffers, picking, selection), from the editor's
// own stage timings (View > Frame times keeps them), and the wall time until the second
// animation frame after the call minus an idle one. SwiftShader's raster is in that last figure
// only: it is the software GPU's, not the editor's.
// Before all that, the start-up time of cold loads and the download size (build/web/metrics.json).
//   BL_E2E_URL=http://127.0.0.1:PORT/ node tests/bench/browser.mjs MODEL_DIR [startup] [MODEL.brl ...]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { menu, openEditor, root } from '../e2e/helpers.mjs';

const dir = process.argv[2];
if (!dir) throw new Error('usage: browser.mjs MODEL_DIR (written by bl_bench models DIR)');
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.floor(s.length / 2)] : NaN; };
const line = (what, ms) => console.log(`${what.padEnd(64)} ${ms.toFixed(2).padStart(10)}`);

// Wall time from now until two animation frames have passed (the first frame that shows a change).
async function untilDrawn(page, fn) {
  return page.evaluate(async (src) => {
    const run = new Function('api', src);
    const two = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const t0 = performance.now();
    const result = run(window.bricklayer);
    const callMs = performance.now() - t0;
    await new Promise((r) => requestAnimationFrame(r));
    const frameMs = performance.now() - t0;  // the editor's frame that syncs and draws it has run
    await new Promise((r) => requestAnimationFrame(r));
    const drawnMs = performance.now() - t0;  // the first frame that shows it (and the next frame's work)
    // A big level change is built over several frames: until it is whole and drawn.
    while (window.bricklayer._debug().surfaceBuild.building || window.bricklayer._debug().surfaceBuild.uploading) await two();
    return { ms: performance.now() - t0, result, callMs, frameMs, drawnMs };
  }, fn);
}

// A file opened while level `level` is set, in a fresh browser, until drawn (as its bounding box)
// and pickable (the picking tree built). Fresh: a second open in the same page reuses the heap
// pages the first one touched (on these VMs about 2.5 ms per fresh MB), which flatters it.
async function freshOpen(name, level) {
  const { browser: b, page: p } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, antialias: true });
  try {
    await menu(p, 'menu.View', 'view.bbox');
    await p.evaluate((l) => window.bricklayer.run({ op: 'setSubdivLevel', level: l }), level);
    await p.route(`**/bench-models/${name}`, (route) => route.fulfill({ path: path.join(dir, name), contentType: 'application/octet-stream' }));
    await p.evaluate(async (file) => { window.benchBytes = new Uint8Array(await (await fetch(`bench-models/${file}`)).arrayBuffer()); }, name);
    await p.waitForTimeout(1500);  // the start-up's work done
    return await p.evaluate(async () => {
      const two = () => new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
      const t0 = performance.now();
      const r = window.bricklayer.open(window.benchBytes, 'model.brl');
      if (!r.ok) throw new Error(JSON.stringify(r));
      await two();
      while (window.bricklayer._debug().surfaceBuild.building || window.bricklayer._debug().surfaceBuild.uploading) await two();
      return performance.now() - t0;
    });
  } finally {
    await b.close();
  }
}

// Start-up: navigation start to the first drawn frame (window.bricklayerReady) in 5 cold loads,
// each in a browser of its own; with the download size, written to build/web/metrics.json.
async function startup() {
  const web = path.join(root, 'build/web');
  const gz = (f) => zlib.gzipSync(fs.readFileSync(path.join(web, f)), { level: 9 }).length;
  const wasmGz = gz('bricklayer.wasm'), jsGz = gz('bricklayer.js'), apiGz = gz('web/bricklayer-api.js'), htmlGz = gz('index.html');
  const runs = [], load = [];
  for (let i = 0; i < 5; ++i) {
    load.push(os.loadavg()[0]);
    const { browser: b, page: p } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, antialias: true });
    try {
      runs.push(await p.evaluate(() => window.bricklayer._metrics.startupMs));
    } finally {
      await b.close();
    }
  }
  runs.sort((a, b) => a - b);
  const metrics = {
    startupMs: runs[2],  // median of 5 cold loads
    startupRunsMs: runs,
    startupMeasures: 'navigation start to the first drawn frame (window.bricklayerReady), headless Chromium, SwiftShader, 127.0.0.1',
    wasmBytes: fs.statSync(path.join(web, 'bricklayer.wasm')).size,
    wasmGzipBytes: wasmGz,
    jsBytes: fs.statSync(path.join(web, 'bricklayer.js')).size,
    jsGzipBytes: jsGz,
    totalGzipBytes: wasmGz + jsGz + apiGz + htmlGz,
    targets: { startupMs: 2000, wasmPlusJsGzipBytes: 1.5e6 },
    meetsStartupTarget: runs[2] < 2000,
    loadAverage1min: Math.round(Math.max(...load) * 100) / 100,
    cpus: os.cpus().length,
    measuredAt: new Date().toISOString(),
  };
  fs.writeFileSync(path.join(web, 'metrics.json'), JSON.stringify(metrics, null, 2) + '\n');
  line('start-up: navigation to the first drawn frame, cold (median of 5)', metrics.startupMs);
  console.log(`${'  (each run; build/web/metrics.json)'.padEnd(64)} ${runs.map((ms) => ms.toFixed(0)).join(' ')}`);
  console.log(`${'  download: wasm + js gzipped (bytes)'.padEnd(64)} ${String(wasmGz + jsGz).padStart(10)}`);
}

const only = process.argv.slice(3);  // optional: the model files to measure
console.log(`${'browser benchmark (median of 20 edits; ms)'.padEnd(64)} ${'ms'.padStart(10)}`);
if (!only.length || only.includes('startup')) await startup();
const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, antialias: true });
page.on('crash', () => console.log('page crashed'));
page.on('console', (m) => { if (m.type() === 'error') console.log('console error:', m.text()); });
if (!only.length || only.includes('sponge100k.brl')) {
  const runs = [];
  for (let run = 0; run < 7; ++run) runs.push(await freshOpen('sponge100k.brl', 1));
  line(`open sponge100k.brl at level 1 in a fresh page (median of 7)`, median(runs));
  console.log(`${'  (each run)'.padEnd(64)} ${runs.map((ms) => ms.toFixed(0)).join(' ')}`);
}
// Each model with its levels and the box its edits fall in (the model's own, so that the added
// cubes land among others: the hard case, contacts all around).
const models = [
  { name: 'sponge.brl', levels: [1, 2], box: [27, 27, 27] },
  // The same with every face textured and a third of them metal: textures must not cost edits.
  { name: 'sponge-textured.brl', levels: [2], box: [27, 27, 27] },
  { name: 'terrain.brl', levels: [1, 2], box: [100, 7, 100] },
  // SwiftShader takes seconds per frame for a million quads: these are drawn as their bounding
  // box (View > Bounding box), so that "until drawn" is the editor's own time.
  { name: 'sponge100k.brl', levels: [1], box: [58, 58, 58], boundingBox: true },
  { name: 'terrain100k.brl', levels: [1], box: [183, 7, 183], boundingBox: true },
];
for (const { name, levels, box, boundingBox } of models.filter((m) => !only.length || only.includes(m.name))) {
  await menu(page, 'menu.View', boundingBox ? 'view.bbox' : 'view.solid');
  // The page fetches the file (a 29 MB model is too big to pass through evaluate()); the
  // timing starts once its bytes are in memory, as after a drop.
  await page.route(`**/bench-models/${name}`, (route) => route.fulfill({ path: path.join(dir, name), contentType: 'application/octet-stream' }));
  const opened = await page.evaluate(async (file) => {
    const b = new Uint8Array(await (await fetch(`bench-models/${file}`)).arrayBuffer());
    const t0 = performance.now();
    const r = window.bricklayer.open(b, 'model.brl');
    const two = () => new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
    await two();
    while (window.bricklayer._debug().surfaceBuild.building || window.bricklayer._debug().surfaceBuild.uploading) await two();
    return { ms: performance.now() - t0, r };
  }, name);
  if (!opened.r.ok) throw new Error(`${name}: ${JSON.stringify(opened.r)}`);
  const cubes = (await page.evaluate(() => window.bricklayer.stats())).cubes;
  line(`open ${name} (${cubes} cubes${boundingBox ? ', drawn as its box' : ''}), until drawn`, opened.ms);
  for (const level of levels) {
    const shown = await untilDrawn(page, `return api.run({op: 'setSubdivLevel', level: ${level}})`);
    if (!shown.result.ok) throw new Error(JSON.stringify(shown.result));
    line(`  level ${level}: switch, until drawn`, shown.ms);
    const idle = [];
    for (let i = 0; i < 5; ++i) idle.push((await untilDrawn(page, 'return null')).ms);
    const call = [], sync = [], drawn = [], stages = { mesh: [], buffers: [], picking: [], selection: [] };
    let seed = 12345;
    const rnd = (n) => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed % n; };
    for (let edit = 0; edit < 20; ++edit) {
      // An empty cell inside the model's box: the hard case (contacts all around).
      let r;
      for (let tries = 0; tries < 200; ++tries) {
        const x = rnd(box[0]), y = rnd(box[1]), z = rnd(box[2]);
        r = await untilDrawn(page, `const t0 = performance.now(); const r = api.run({op: 'addCube', x: ${x}, y: ${y}, z: ${z}}); return {r, ms: performance.now() - t0};`);
        if (r.result.r.ok) break;
      }
      if (!r.result.r.ok) throw new Error('no free cell found');
      const t = (await page.evaluate(() => window.bricklayer._debug())).frameTimes.lastEdit;
      call.push(r.result.ms);
      drawn.push(r.ms - median(idle));
      sync.push(t.mesh + t.buffers + t.picking + t.selection);
      for (const k of Object.keys(stages)) stages[k].push(t[k]);
      await untilDrawn(page, 'return api.undo()');
    }
    line(`  level ${level}: edit, JS call (command: cubes, shell, surface)`, median(call));
    line(`  level ${level}: edit, frame sync (buffers ${median(stages.buffers).toFixed(2)}, picking ${median(stages.picking).toFixed(2)}, tint ${median(stages.selection).toFixed(2)})`, median(sync));
    line(`  level ${level}: edit, until drawn minus an idle frame (with raster)`, median(drawn));
    if (name === 'sponge.brl' && level === 2) {
      // A GLB of what is shown: written at once (the page is held for it), and through the export
      // worker (the page's longest frame meanwhile is what a user feels).
      const atOnce = await page.evaluate(() => {
        const t0 = performance.now();
        const bytes = window.bricklayer.export('glb');
        return { ms: performance.now() - t0, size: bytes.byteLength };
      });
      line(`  level ${level}: GLB export at once (${(atOnce.size / 1048576).toFixed(1)} MB), the page held`, atOnce.ms);
      // Drawn as its box meanwhile: SwiftShader's seconds of raster per frame of this level would
      // be the longest frame, not the export.
      await menu(page, 'menu.View', 'view.bbox');
      const worker = await page.evaluate(async () => {
        let longest = 0, last = performance.now(), going = true;
        const tick = () => { const now = performance.now(); longest = Math.max(longest, now - last); last = now; if (going) requestAnimationFrame(tick); };
        requestAnimationFrame(tick);
        const t0 = performance.now();
        await window.bricklayer.exportInBackground('glb');
        going = false;
        return { ms: performance.now() - t0, longest };
      });
      line(`  level ${level}: GLB export through the worker, until its bytes`, worker.ms);
      line(`  level ${level}:   the page's longest frame meanwhile (drawn as its box)`, worker.longest);
      await menu(page, 'menu.View', 'view.solid');
    }
  }
  await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 0 }));
  if (name.includes('100k')) continue;  // the autosave is measured on the 10k-cube models
  // The autosave of unsaved work (every 2 s): written a slice per frame, stored by a worker. Two
  // rounds: the second reuses the text of unchanged cubes.
  for (let round = 1; round <= 2; ++round) {
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 60, y: 0, z: 0 }));
    await page.waitForTimeout(3500);
    const a = await page.evaluate(() => window.bricklayer._metrics.autosave);
    line(`  autosave ${round}: median slice (of ${a.steps}; ${a.totalMs.toFixed(1)} ms in all)`, a.medianMs);
    line(`  autosave ${round}: longest slice (the 2-core VM's scheduling and GC in it)`, a.longestMs);
    await page.evaluate(() => window.bricklayer.undo());
  }
}
// Post-processing at the size of real meshes: a closed quad mesh of 98,304 faces opened as an OBJ
// (as from Blender), subdivided once to 393,216 faces, then single edits as a user makes them:
// one vertex selected, moved, the select mode switched, a face coloured. Drawn as its box.
async function postProcessing() {
  const name = 'box128.obj';
  await menu(page, 'menu.View', 'view.bbox');
  await page.route(`**/bench-models/${name}`, (route) => route.fulfill({ path: path.join(dir, name), contentType: 'text/plain' }));
  await page.evaluate(async (file) => { window.benchBytes = new Uint8Array(await (await fetch(`bench-models/${file}`)).arrayBuffer()); }, name);
  const opened = await untilDrawn(page, `return api.open(window.benchBytes, '${name}')`);
  if (!opened.result.ok) throw new Error(`${name}: ${JSON.stringify(opened.result)}`);
  line(`open ${name} (${(await page.evaluate(() => window.bricklayer.stats())).faces} faces), until drawn`, opened.ms);
  const subdivided = await untilDrawn(page, "return api.run({op: 'ppSubdivide', level: 1})");
  if (!subdivided.result.ok) throw new Error(JSON.stringify(subdivided.result));
  const faces = subdivided.result.faces;
  line(`  Subdivide once (${faces} faces), until drawn`, subdivided.drawnMs);
  line(`    until its frame has run (command, upload, draw; the next frame starts on the picking tree)`, subdivided.frameMs);
  line(`    until pickable (its picking tree built over the next frames)`, subdivided.ms);
  const afterSubdivide = (await page.evaluate(() => window.bricklayer._debug())).frameTimes.lastSync;
  line(`    the command`, subdivided.callMs);
  line(`    the view's sync (buffers ${afterSubdivide.buffers.toFixed(1)}, picking ${afterSubdivide.picking.toFixed(1)})`,
    afterSubdivide.mesh + afterSubdivide.buffers + afterSubdivide.picking + afterSubdivide.selection);
  const idle = [];
  for (let i = 0; i < 5; ++i) idle.push((await untilDrawn(page, 'return null')).ms);
  const verts = (await page.evaluate(() => window.bricklayer.stats())).vertices;
  // Each of 20 edits timed (`setup` first, untimed); RND_V, RND_F: a random vertex, face; ODD: 0, 1, 0, ...
  // What it costs the main thread more than a redraw: the call and the view's sync in the next
  // frame (buffers, picking tree, selection tint); and the wall time until drawn, minus an idle
  // frame's (it moves in steps of the display's 16.7 ms frames).
  const measure = async (what, src, setup = '') => {
    const drawn = [], sync = [], over = [], stages = { buffers: [], picking: [], selection: [] };
    let seed = 4242;
    const rnd = (n) => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed % n; };
    for (let i = 0; i < 20; ++i) {
      if (setup) await untilDrawn(page, setup);
      const r = await untilDrawn(page, src.replace(/RND_V/g, String(rnd(verts))).replace(/RND_F/g, String(rnd(faces))).replace(/ODD/g, String(i % 2)));
      if (r.result && r.result.ok === false) throw new Error(`${what}: ${JSON.stringify(r.result)}`);
      const t = (await page.evaluate(() => window.bricklayer._debug())).frameTimes.lastSync;
      drawn.push(r.ms - median(idle));
      sync.push(t.mesh + t.buffers + t.picking + t.selection);
      over.push(r.callMs + t.mesh + t.buffers + t.picking + t.selection);
      for (const k of Object.keys(stages)) stages[k].push(t[k]);
    }
    line(`  ${what}: main thread over a redraw (call + sync)`, median(over));
    line(`    sync (buffers ${median(stages.buffers).toFixed(2)}, picking ${median(stages.picking).toFixed(2)}, tint ${median(stages.selection).toFixed(2)})`, median(sync));
    line(`    until drawn minus an idle frame`, median(drawn));
  };
  // A redraw: a command that changes nothing (refused) still has the editor draw a frame.
  await measure('a redraw (a refused command; its sync is the last edit\'s)', "api.run({op: 'ppMove'}); return null");
  await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'vertex' }));
  await measure('select one vertex', "return api.run({op: 'select', vertices: [RND_V]})");
  await measure('move the selected vertex', "return api.run({op: 'ppMove', mode: 'relative', y: ODD ? -0.05 : 0.05})");
  await measure('undo a move', 'return api.undo()', "api.run({op: 'ppMove', mode: 'relative', y: 0.05}); return null");
  await measure('switch the select mode (face / vertex)', "return api.run({op: 'setSelectMode', mode: ODD ? 'vertex' : 'face'})");
  await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'face' }));
  await measure('select one face', "return api.run({op: 'select', faces: [RND_F]})");
  await measure('colour the selected face', "return api.run({op: 'ppColor', color: [ODD, 0.5, 0.2]})");
  await menu(page, 'menu.View', 'view.solid');
}
if (!only.length || only.includes('box128.obj')) await postProcessing();
if (errors.length) console.log('page errors:', errors.join('\n'));
await browser.close();
