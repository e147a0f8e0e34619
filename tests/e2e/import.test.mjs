// Import into post-processing through the page: File > Open with an exported GLB and STL (the
// picker offers .glb, .gltf and .stl) opens them as meshes; a broken GLB shows a red status
// message and leaves the model as it was.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, click, stats, screenshot, openThroughPicker } from './helpers.mjs';

const exportBytes = (page, format) =>
  page.evaluate((f) => Array.from(window.bricklayer.export(f)), format).then((a) => Buffer.from(a));

test('File > Open reads exported GLB and STL into post-processing; a broken GLB changes nothing', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const start = await stats(page);
    assert.equal(start.phase, 'modelling');
    assert.ok(start.triangles > 0);
    const glb = await exportBytes(page, 'glb');
    const stl = await exportBytes(page, 'stl');
    assert.equal(stl.readUInt32LE(80), start.triangles, 'the STL holds the triangles of stats()');

    let d = await openThroughPicker(page, 'ship.glb', glb);
    assert.equal(d.statusIsError, false, d.status);
    assert.equal(await page.evaluate(() => document.getElementById('bl-file-input').accept), '.brl,.obj,.glb,.gltf,.stl');
    let s = await stats(page);
    assert.equal(s.phase, 'post-processing');
    assert.equal(s.faces, start.triangles, 'one face per triangle of the GLB');
    assert.ok(s.closed, 'the welded GLB is closed');
    assert.ok(Math.abs(s.volume - start.volume) < 1e-4 * start.volume, `volume ${s.volume} vs ${start.volume}`);
    await screenshot(page, 'import-01-glb');

    d = await openThroughPicker(page, 'ship.stl', stl);
    assert.equal(d.statusIsError, false, d.status);
    s = await stats(page);
    assert.equal(s.phase, 'post-processing');
    assert.equal(s.faces, start.triangles, 'one face per STL triangle');
    assert.ok(s.closed, 'the welded STL is closed');

    const before = await stats(page);
    const broken = glb.subarray(0, glb.length - 9);
    d = await openThroughPicker(page, 'broken.glb', broken);
    assert.equal(d.statusIsError, true, `the status bar shows an error: "${d.status}"`);
    assert.match(d.status, /broken\.glb/);
    assert.match(d.status, /truncated at byte/);
    assert.deepEqual(await stats(page), before, 'the model is unchanged');
    await screenshot(page, 'import-02-broken-glb');

    // The import is one undoable step: undo goes back to the GLB, then to the start model.
    await page.evaluate(() => window.bricklayer.undo());
    s = await stats(page);
    assert.equal(s.faces, start.triangles);
    await page.evaluate(() => { window.bricklayer.undo(); window.bricklayer.undo(); });
    assert.equal((await stats(page)).phase, 'modelling');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
