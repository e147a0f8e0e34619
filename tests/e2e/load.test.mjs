// The page loads: a WebGL2 context, no console errors, a first frame drawn, sharp on HiDPI,
// follows window resizes. Measures the startup time and the gzipped download size and writes
// them to build/web/metrics.json.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { openEditor, screenshot, nextFrames, root, stats, debug, menu, decodePng, waitAsleep, waitFrameAfter, waitForWidget, url } from './helpers.mjs';

// Distinct colours of a screenshot (decoded in node: the page's strict CSP lets no data: URL be fetched).
function distinctColours(png) {
  const { data } = decodePng(png);
  const seen = new Set();
  for (let i = 0; i < data.length; i += 4 * 7) seen.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
  return seen.size;
}

test('page loads with WebGL2, draws the spaceship, no console errors', async () => {
  const { browser, page, errors } = await openEditor({ deviceScaleFactor: 1, antialias: true });  // as a user sees it
  try {
    const gl = await page.evaluate(() => {
      const c = document.getElementById('canvas');
      const ctx = c.getContext('webgl2');
      return { webgl2: !!ctx && ctx instanceof WebGL2RenderingContext, version: ctx && ctx.getParameter(ctx.VERSION) };
    });
    assert.ok(gl.webgl2, 'the canvas has a WebGL2 context');
    const s = await stats(page);
    assert.equal(s.ok, true);
    const shipCubes = fs.readFileSync(path.join(root, 'examples/spaceship.brl'), 'utf8').split('\n').filter((l) => l.startsWith('cube ')).length;
    assert.equal(s.cubes, shipCubes, 'examples/spaceship.brl is open at start');
    const overlayHidden = await page.evaluate(() => document.getElementById('overlay').classList.contains('hidden'));
    assert.ok(overlayHidden, 'the loading indicator is gone');
    await nextFrames(page, 5);
    const file = await screenshot(page, '01-start');
    const colours = distinctColours(fs.readFileSync(file));
    assert.ok(colours > 20, `the first frame is drawn (${colours} distinct colours)`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('canvas is sized by devicePixelRatio and follows resizes', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 900, height: 600 }, deviceScaleFactor: 2 });
  try {
    const size = () => page.evaluate(() => {
      const c = document.getElementById('canvas');
      return { w: c.width, h: c.height, cssW: c.clientWidth, cssH: c.clientHeight, dpr: devicePixelRatio };
    });
    let s = await size();
    assert.equal(s.cssW, 900);
    assert.equal(s.w, 1800, `drawing buffer ${s.w}x${s.h} for CSS ${s.cssW}x${s.cssH} at dpr ${s.dpr}`);
    assert.equal(s.h, 1200);
    await screenshot(page, '01-hidpi');
    await page.setViewportSize({ width: 1100, height: 700 });
    await nextFrames(page, 6);
    s = await size();
    assert.equal(s.cssW, 1100);
    assert.equal(s.w, 2200, 'the drawing buffer follows the window');
    assert.equal(s.h, 1400);
    const d = await debug(page);
    assert.ok(Math.abs(d.viewport.x + d.viewport.w - 1100) < 400, 'the UI laid itself out for the new size');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('without WebGL2 the page says so clearly', async () => {
  const { browser, page, errors } = await openEditor({ extraArgs: ['--disable-webgl', '--disable-webgl2'], waitReady: false });
  try {
    const outcome = await page.evaluate(() => window.bricklayerReady.then(() => 'ready', (e) => e.message));
    assert.match(outcome, /needs WebGL 2/);
    const text = await page.textContent('#status');
    assert.match(text, /needs WebGL 2/);
    assert.ok(await page.isVisible('#overlay'), 'the message is visible');
    await screenshot(page, '01-no-webgl2');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('input while the wasm is still loading throws nothing and is not lost', async () => {
  const { browser, page, errors } = await openEditor({ waitReady: false, address: 'about:blank' });
  try {
    // The wasm held back until the page has had input, a resize and a canvas size change: each
    // wakes the main loop, which must wait for the runtime (Module._bl_wake throws before it).
    let release;
    const held = new Promise((resolve) => { release = resolve; });
    await page.route('**/bricklayer.wasm', async (route) => { await held; await route.continue(); });
    await page.goto(url);
    await page.waitForFunction(() => typeof Module !== 'undefined' && !Module.calledRun);
    await page.mouse.move(200, 200);
    await page.keyboard.press('Shift');
    await page.setViewportSize({ width: 1200, height: 780 });
    await page.evaluate(() => window.dispatchEvent(new Event('resize')));
    release();
    await page.evaluate(() => window.bricklayerReady);
    await waitAsleep(page);
    assert.deepEqual(errors, [], 'no page errors');
    assert.equal((await stats(page)).ok, true, 'the editor runs');
  } finally {
    await browser.close();
  }
});

test('a lost WebGL context is reported on the page', async () => {
  const { browser, page } = await openEditor();
  try {
    await page.evaluate(() => document.getElementById('canvas').getContext('webgl2').getExtension('WEBGL_lose_context').loseContext());
    await page.waitForFunction(() => /graphics context was lost/.test(document.getElementById('status').textContent));
    assert.ok(await page.isVisible('#overlay'));
    const s = await stats(page);
    assert.ok(s.ok && s.cubes > 0, 'the model is still there (the API still answers)');
  } finally {
    await browser.close();
  }
});

// The start-up time itself is measured by tools/bench browser (median of cold loads, written to
// build/web/metrics.json): a time is not a test's to assert.
test('the download stays within its size budget, and a cold load reports its start-up time', async () => {
  const web = path.join(root, 'build/web');
  const gz = (f) => zlib.gzipSync(fs.readFileSync(path.join(web, f)), { level: 9 }).length;
  const wasmGz = gz('bricklayer.wasm'), jsGz = gz('bricklayer.js');
  console.log(`# wasm ${wasmGz} B + js ${jsGz} B gzipped = ${wasmGz + jsGz} B`);
  assert.ok(wasmGz + jsGz < 1.5e6, `gzipped wasm + js ${wasmGz + jsGz} B < 1.5 MB`);
  const { browser, page } = await openEditor({ fresh: true });
  try {
    const startupMs = await page.evaluate(() => window.bricklayer._metrics.startupMs);
    assert.ok(startupMs > 0 && Number.isFinite(startupMs), `start-up reported: ${startupMs} ms`);
  } finally {
    await browser.close();
  }
});

test('an idle editor draws no frames; input and changes from the JS API draw again', async () => {
  const { browser, page, errors } = await openEditor({ settle: true });  // the editor as a user has it
  try {
    const frameNow = () => page.evaluate(() => window.bricklayer._debug());
    // Asleep once the start-up has settled; a second later still nothing was drawn.
    const a = await waitAsleep(page);
    await page.waitForTimeout(1000);
    const b = await frameNow();
    assert.equal(b.frame, a.frame, 'no frame drawn while idle');
    // Not even a tick per animation frame: the loop sleeps until something wakes it (reading
    // the debug state does not).
    assert.equal(b.idleTicks, a.idleTicks, 'the main loop sleeps while idle');
    assert.ok(b.asleep, 'still asleep');
    // Each of these wakes it and draws (a wait with a limit: never drawn fails the test).
    await page.mouse.move(300, 300);
    const c = await waitFrameAfter(page, b.frame, 10000).catch(() => frameNow());
    assert.ok(c.frame > b.frame, 'a mouse move draws');
    const d = await waitAsleep(page);
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 40, y: 0, z: 0 }));
    const e = await waitFrameAfter(page, d.frame, 10000).catch(() => frameNow());
    assert.ok(e.frame > d.frame, 'a command from the JS API draws');
    // The post-processing phase idles too (the cube surface it no longer shows is not waited for).
    const entered = await page.evaluate(() => window.bricklayer.run({ op: 'enterPostProcessing', level: 1 }));
    assert.equal(entered.ok, true, JSON.stringify(entered));
    const f = await waitAsleep(page);
    await page.waitForTimeout(1000);
    const g = await frameNow();
    assert.equal(g.frame, f.frame, 'no frame drawn while idle in post-processing');
    assert.equal(g.idleTicks, f.idleTicks, 'the main loop sleeps in post-processing too');
    // A key press on the sleeping editor is seen: the Select mode shortcut (3: Face) takes effect.
    await page.keyboard.press('3');
    const h = await waitFrameAfter(page, g.frame, 10000).catch(() => frameNow());
    assert.ok(h.frame > g.frame, 'a key press wakes the loop and draws');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('a tooltip comes up after the pointer rests on a control, while the loop sleeps in between', async () => {
  const { browser, page, errors } = await openEditor({ settle: true });
  try {
    await waitAsleep(page);
    const r = await waitForWidget(page, 'addcube.add');
    await page.mouse.move(r.x + r.w / 2, r.y + r.h / 2);
    // The move draws a few frames (the status bar shows the tip at once), then the loop sleeps
    // with no tooltip yet: the tooltip's own frame comes at its time.
    const early = await waitAsleep(page);
    assert.match(early.statusShown, /Add a cube/, 'the status bar shows the tip at once');
    const tip = await page.waitForFunction(() => window.bricklayer._debug().tooltip, null, { polling: 'raf', timeout: 10000 });
    assert.match(await tip.jsonValue(), /Add a cube/, 'the tooltip says what the control does');
    assert.ok(early.tooltip === '' || early.frame < (await debug(page)).frame, 'the tooltip was drawn in a frame of its own');
    assert.ok((await waitAsleep(page)).tooltip, 'asleep again, the tooltip on the screen');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('View > Frame times shows the frame time and the last edit by stage', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await menu(page, 'menu.View', 'view.frame_times');
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 2 }));
    await nextFrames(page, 4);
    const t = (await debug(page)).frameTimes;
    assert.equal(t.shown, true);
    assert.ok(t.frameMs > 0, 'a frame time');
    assert.ok(t.lastEdit.faces > 1000, 'the level-2 spaceship is what was timed');
    // The picking tree of these 466 slots can take less than the browser clock's 0.1 ms step.
    assert.ok(t.lastEdit.mesh > 0 && t.lastEdit.buffers > 0 && t.lastEdit.picking >= 0, `stages timed: ${JSON.stringify(t.lastEdit)}`);
    assert.equal(t.lastEdit.slots, t.lastEdit.slotsTotal, 'a level change redoes every shell slot');
    const whole = t.lastEdit.bytes;
    // One cube added away from the model: only the slots it reached are redone and uploaded.
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 40, y: 0, z: 0 }));
    await nextFrames(page, 4);
    const edit = (await debug(page)).frameTimes.lastEdit;
    assert.ok(edit.slots >= 6 && edit.slots < edit.slotsTotal / 4, `a local edit: ${JSON.stringify(edit)}`);
    assert.ok(edit.bytes > 0 && edit.bytes < whole / 4, `only the changed ranges uploaded: ${edit.bytes} of ${whole} bytes`);
    await screenshot(page, 'frame-times');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
