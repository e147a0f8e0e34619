// A big export is written by the export worker (web/bricklayer-export-worker.js), not on the
// page's main thread: a progress bar with its stages and Cancel shows in the view, the editor
// keeps editing meanwhile, the file is the model as it was when the export began, Cancel saves
// nothing, and a second export waits for the first. By mouse (1280 x 800) and by finger
// (1024 x 768, 390 x 844). The model is drawn as its bounding box, so that SwiftShader's raster
// stays out of the way.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {
  openEditor, click, tap, menu, rects, stats, debug, screenshot, saveDownload, waitForWidget, nextFrames, exportThroughMenu,
} from './helpers.mjs';

// The spaceship at level 4 (92,000 faces: written in the background); the worker holds `holdMs`
// after each of its 4 or 5 progress reports (bricklayer._setExportHold), so that the job lasts
// long enough on any machine for the test to see it under way and act on it.
async function bigModel(page, holdMs) {
  await menu(page, 'menu.View', 'view.bbox');
  await page.evaluate((ms) => window.bricklayer._setExportHold(ms), holdMs);
  await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 4 }));
  await page.waitForFunction(() => {
    const b = window.bricklayer._debug().surfaceBuild;
    return !b.building && !b.uploading;
  }, null, { timeout: 120000 });
  return stats(page);
}

const exportState = (page) => page.evaluate(() => window.bricklayer._debug().backgroundExport);
async function whileExporting(page) {
  await page.waitForFunction(() => window.bricklayer._debug().backgroundExport.active, null, { timeout: 20000, polling: 20 });
}

// Faces of an OBJ file (its "f" lines).
const objFaces = (file) => fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.startsWith('f ')).length;

test('mouse: a level-4 OBJ export runs in the background with its stages; the editor edits meanwhile', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const before = await bigModel(page, 1500);
    assert.ok(before.faces > 50000, `a big export (${before.faces} faces)`);
    // Every frame's Cancel while the bar shows: it stays where it is as the stage's text changes
    // (a one-line stage and a two-line one), so a click or tap lands on it in any frame.
    await page.evaluate(() => {
      window.cancelRects = [];
      const tick = () => {
        const shown = window.bricklayer._widgetRects();
        if (shown.some((w) => w.id === 'view.export_progress')) {
          const c = shown.find((w) => w.id === 'view.cancel_export');
          window.cancelRects.push(c ? `${c.x},${c.y},${c.w},${c.h}` : 'none');
        }
        if (!window.stopCancelRects) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const downloads = exportThroughMenu(page, 'file.export_obj', 2);
    await whileExporting(page);
    assert.match((await debug(page)).status, /Exporting OBJ in the background/);
    const bar = await waitForWidget(page, 'view.export_progress');
    const view = (await rects(page)).find((r) => r.id === 'view');
    if (view) assert.ok(bar.y + bar.h <= view.y + view.h && bar.y > view.y, 'the bar is in the view');
    // Its stages, in order, while the main thread is free: a command runs and is drawn at once.
    const stages = new Set();
    let edited = null;
    for (let s = await exportState(page); s.active; s = await exportState(page)) {
      stages.add(s.stage);
      if (!edited && /Subdividing/.test(s.stage)) {
        await screenshot(page, 'export-background-mouse');
        edited = await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: -5, y: 0, z: 0 }));
      }
      await page.waitForTimeout(30);
    }
    assert.ok(stages.has('Subdividing to level 4'), `stages seen: ${[...stages]}`);
    const cancelAt = await page.evaluate(() => { window.stopCancelRects = true; return window.cancelRects; });
    assert.ok(cancelAt.length > 10, `frames seen with the bar: ${cancelAt.length}`);
    assert.deepEqual([...new Set(cancelAt)], [cancelAt[0]], 'Cancel stays put through every stage');
    assert.equal(edited && edited.ok, true, 'an edit ran while the file was written');
    const files = await downloads;
    assert.deepEqual(files.map((d) => d.suggestedFilename()).sort(), ['spaceship.mtl', 'spaceship.obj']);
    const obj = await saveDownload(files.find((d) => /\.obj$/.test(d.suggestedFilename())), 'background.obj');
    assert.equal(objFaces(obj), before.faces, 'the file is the model as it was when the export began');
    assert.equal((await stats(page)).cubes, before.cubes + 1);
    assert.match((await debug(page)).status, /^Saved spaceship\.obj, spaceship\.mtl/);
    assert.equal((await rects(page)).some((r) => r.id === 'view.export_progress'), false, 'the bar is gone');
    // A small export is written at once, as before.
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 0 }));
    const [stl] = await exportThroughMenu(page, 'file.export_stl');
    assert.match(stl.suggestedFilename(), /\.stl$/);
    assert.equal((await exportState(page)).active, false);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('mouse: Cancel stops a background export and saves nothing; a second export waits for the first', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await bigModel(page, 5000);  // a dialog's three clicks happen while it runs
    const got = [];
    page.on('download', (d) => got.push(d.suggestedFilename()));
    await exportThroughMenu(page, 'file.export_glb', 0);
    await whileExporting(page);
    // Another export meanwhile is refused with a message; the first goes on.
    await click(page, 'menu.File');
    await click(page, 'file.export_dialog');
    await click(page, 'export.ok');
    const refused = await debug(page);
    assert.match(refused.status, /an export is being written; wait for it or cancel it first/);
    assert.equal(refused.backgroundExport.active, true);
    await screenshot(page, 'export-background-refused');
    await click(page, 'export.cancel');  // the dialog kept its choices and said why; it closes
    await click(page, 'view.cancel_export');
    const after = await debug(page);
    assert.equal(after.backgroundExport.active, false);
    assert.match(after.status, /Export GLB cancelled: nothing was saved/);
    // Its worker is gone (terminated: it can post nothing more), and the held messages it had
    // posted are dropped: nothing is downloaded, then or after the next export.
    assert.equal(await page.evaluate(() => window.bricklayer._metrics.exportWorkers), 0, 'the worker was terminated');
    await nextFrames(page, 3);
    assert.deepEqual(got, [], 'nothing was downloaded');
    assert.match((await debug(page)).status, /cancelled/, 'and nothing said otherwise later');
    // The next export works (at full speed).
    await page.evaluate(() => window.bricklayer._setExportHold(0));
    const [glb] = await exportThroughMenu(page, 'file.export_glb');
    assert.equal(glb.suggestedFilename(), 'spaceship.glb');
    assert.deepEqual(got, ['spaceship.glb'], 'only the second export was downloaded');
    const bytes = fs.readFileSync(await saveDownload(glb, 'background.glb'));
    assert.equal(bytes.subarray(0, 4).toString(), 'glTF');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

for (const { name, viewport } of [
  { name: 'tablet 1024 x 768', viewport: { width: 1024, height: 768 } },
  { name: 'phone 390 x 844', viewport: { width: 390, height: 844 } },
]) {
  test(`finger, ${name}: the export's bar and Cancel are on the screen and a tap cancels`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await bigModel(page, 3000);
      await tap(page, 'menu.File');
      await tap(page, 'file.export_dialog');
      await waitForWidget(page, 'export.ok');
      await nextFrames(page, 3);
      await tap(page, 'export.ok');
      await whileExporting(page);
      const bar = await waitForWidget(page, 'view.export_progress');
      const cancel = await waitForWidget(page, 'view.cancel_export');
      for (const r of [bar, cancel])
        assert.ok(r.x >= 0 && r.y >= 0 && r.x + r.w <= viewport.width && r.y + r.h <= viewport.height, `${r.id} on the screen`);
      assert.ok(cancel.h >= 43.5, `Cancel is finger-sized (${cancel.h} px)`);
      await screenshot(page, `export-background-${viewport.width}`);
      await tap(page, 'view.cancel_export');
      assert.equal((await exportState(page)).active, false);
      assert.match((await debug(page)).status, /cancelled/);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

test('JS API: exportInBackground writes in the worker what export() writes, tells its stages, one at a time', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const r = await page.evaluate(async () => {
      const api = window.bricklayer;
      const stages = [];
      const running = api.exportInBackground('stl', { subdiv: 2, scale: 10, unit: 'mm' }, (stage, f) => stages.push([stage, f]));
      const second = await api.exportInBackground('glb').then(() => 'written', (e) => e.message);
      const files = await running;
      const direct = api.exportFiles('stl', { subdiv: 2, scale: 10, unit: 'mm' });
      const triangles = (b) => new DataView(b.buffer, b.byteOffset).getUint32(80, true);
      const bad = await api.exportInBackground('stl', { subdiv: 9 }).then(() => 'written', (e) => e.message);
      const none = await api.exportInBackground('obj', { selection: true }).then(() => 'written', (e) => e.message);
      return {
        second, bad, none, stages: stages.map((s) => s[0]), fractions: stages.map((s) => s[1]),
        names: files.map((f) => f.name), directNames: direct.map((f) => f.name),
        size: files[0].bytes.length, directSize: direct[0].bytes.length,
        triangles: triangles(files[0].bytes), directTriangles: triangles(direct[0].bytes),
      };
    });
    assert.equal(r.second, 'an export is being written');
    assert.deepEqual(r.names, r.directNames);
    assert.equal(r.size, r.directSize);
    assert.equal(r.triangles, r.directTriangles);
    assert.equal(r.stages[0], 'Building the shell');
    assert.ok(r.stages.includes('Subdividing to level 2'), `stages: ${r.stages}`);
    assert.equal(r.stages.at(-1), 'Writing STL');
    assert.ok(r.fractions.every((f) => f >= 0 && f <= 1));
    assert.match(r.bad, /subdiv must be/);
    assert.match(r.none, /nothing is selected/);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
