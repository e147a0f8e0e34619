// Files through the UI: File > Export GLB / OBJ / STL as browser downloads (checked by
// gltf-validator, by parsing, by admesh), File > Open through the file picker, a broken file
// (error in the status bar, model unchanged), drag-and-drop onto the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import {
  openEditor, click, hover, menu, rects, stats, debug, screenshot, saveDownload, root, nextFrames, waitForWidget, openThroughPicker, exportThroughMenu,
} from './helpers.mjs';

const require = createRequire(import.meta.url);
const validator = require('../node_modules/gltf-validator');

test('File > Export GLB, OBJ, STL', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const s = await stats(page);
    assert.ok(s.cubes > 0);

    // GLB -> gltf-validator: no errors, no warnings.
    const [glb] = await exportThroughMenu(page, 'file.export_glb');
    assert.match(glb.suggestedFilename(), /\.glb$/);
    const glbFile = await saveDownload(glb);
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(glbFile)), {
      uri: path.basename(glbFile),
      externalResourceFunction: () => Promise.reject(new Error('a GLB needs no external resources')),
    });
    assert.equal(report.issues.numErrors, 0, JSON.stringify(report.issues.messages.slice(0, 5)));
    assert.equal(report.issues.numWarnings, 0, JSON.stringify(report.issues.messages.slice(0, 5)));
    assert.equal(report.info.totalTriangleCount, s.triangles, 'the GLB has the triangles of stats()');

    // OBJ + MTL -> parse: faces, mtllib, usemtl; the MTL defines the materials used.
    const objDownloads = await exportThroughMenu(page, 'file.export_obj', 2);
    const byExt = Object.fromEntries(objDownloads.map((d) => [path.extname(d.suggestedFilename()), d]));
    assert.ok(byExt['.obj'] && byExt['.mtl'], `an .obj and an .mtl: ${objDownloads.map((d) => d.suggestedFilename())}`);
    const obj = fs.readFileSync(await saveDownload(byExt['.obj']), 'utf8');
    const mtl = fs.readFileSync(await saveDownload(byExt['.mtl']), 'utf8');
    const lines = obj.split('\n');
    const v = lines.filter((l) => l.startsWith('v ')).length;
    const f = lines.filter((l) => l.startsWith('f '));
    const mtllib = lines.find((l) => l.startsWith('mtllib '));
    const usemtl = [...new Set(lines.filter((l) => l.startsWith('usemtl ')).map((l) => l.slice(7).trim()))];
    assert.ok(v > 0 && f.length > 0, `vertices ${v}, faces ${f.length}`);
    assert.equal(mtllib && mtllib.slice(7).trim(), byExt['.mtl'].suggestedFilename(), 'mtllib names the .mtl');
    assert.ok(usemtl.length > 0, 'usemtl present');
    for (const m of usemtl) assert.match(mtl, new RegExp(`newmtl ${m}\\b`), `material ${m} is in the .mtl`);
    for (const face of f) {
      const idx = face.slice(2).trim().split(/\s+/).map((t) => parseInt(t, 10));
      assert.ok(idx.length >= 3 && idx.every((i) => i >= 1 && i <= v), `face indices in range: ${face}`);
    }

    // STL -> admesh -e: no disconnected or backwards edges.
    const [stl] = await exportThroughMenu(page, 'file.export_stl');
    assert.match(stl.suggestedFilename(), /\.stl$/);
    const stlFile = await saveDownload(stl);
    const out = execFileSync('admesh', ['-e', stlFile], { encoding: 'utf8' });
    const num = (re) => { const m = out.match(re); assert.ok(m, `admesh printed ${re}`); return Number(m[1]); };
    assert.equal(num(/Number of facets\s*:\s*(\d+)/), s.triangles, 'STL facets = stats().triangles');
    assert.equal(num(/Facets with 1 disconnected edge\s*:\s*(\d+)/), 0);
    assert.equal(num(/Facets with 2 disconnected edges\s*:\s*(\d+)/), 0);
    assert.equal(num(/Facets with 3 disconnected edges\s*:\s*(\d+)/), 0);
    assert.equal(num(/Backwards edges\s*:\s*(\d+)/), 0);
    assert.ok(Math.abs(num(/Volume\s*:\s*([-\d.eE+]+)/) - s.volume) < 1e-3 * Math.max(1, s.volume), 'admesh volume = stats().volume');
    await screenshot(page, '08-exported');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

function cubeLines(file) {
  return fs.readFileSync(file, 'utf8').split('\n').filter((l) => l.startsWith('cube ')).length;
}

test('File > Open through the file picker; a broken file shows an error and changes nothing', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const chair = path.join(root, 'examples/chair.brl');
    let d = await openThroughPicker(page, 'chair.brl', fs.readFileSync(chair));
    assert.equal(d.statusIsError, false, d.status);
    let s = await stats(page);
    assert.equal(s.cubes, cubeLines(chair), 'the chair is open');
    await screenshot(page, '09-opened-chair');

    const before = await stats(page);
    d = await openThroughPicker(page, 'broken.brl', Buffer.from('type 1\ncube 0 0 zero 1 1 1\n'));
    assert.equal(d.statusIsError, true, `the status bar shows an error: "${d.status}"`);
    assert.match(d.status, /broken\.brl/);
    assert.deepEqual(await stats(page), before, 'the model is unchanged');
    await screenshot(page, '10-broken-file');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

async function drop(page, name, text) {
  await page.evaluate(({ name, text }) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], name));
    const canvas = document.getElementById('canvas');
    const opts = { dataTransfer: dt, bubbles: true, cancelable: true, clientX: 400, clientY: 300 };
    canvas.dispatchEvent(new DragEvent('dragenter', opts));
    canvas.dispatchEvent(new DragEvent('dragover', opts));
    canvas.dispatchEvent(new DragEvent('drop', opts));
  }, { name, text });
  for (let i = 0; i < 50; ++i) {
    await nextFrames(page, 2);
    const d = await debug(page);
    const status = d.status || (d.jsApi && d.jsApi.status) || '';
    if (status.includes(name)) return { status, isError: d.statusIsError };
  }
  return { status: '', isError: undefined };
}

test('a file dropped onto the page opens; a broken one shows an error', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const sphere = path.join(root, 'examples/sphere.brl');
    let r = await drop(page, 'sphere.brl', fs.readFileSync(sphere, 'utf8'));
    assert.ok(r.status.includes('sphere.brl'), `status after the drop: "${r.status}"`);
    assert.equal((await stats(page)).cubes, cubeLines(sphere), 'the dropped sphere is open');
    await screenshot(page, '11-dropped-sphere');
    const before = await stats(page);
    r = await drop(page, 'bad.brl', 'this is not a model');
    assert.ok(/bad\.brl/.test(r.status) && r.isError !== false, `an error for the broken drop: "${r.status}"`);
    assert.deepEqual(await stats(page), before, 'the model is unchanged');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('Ctrl+S saves the model as a download, not the page', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await page.evaluate(() => {
      window.__lastKey = null;
      window.addEventListener('keydown', (e) => { window.__lastKey = { key: e.key, prevented: e.defaultPrevented }; });
    });
    await menu(page, 'menu.File', 'file.new');  // an edit (undoable)
    assert.equal(await page.evaluate(() => window.bricklayer.unsavedChanges()), true);
    await page.mouse.click(400, 400, { button: 'middle' });  // focus the page without editing
    const download = page.waitForEvent('download', { timeout: 15000 });
    await page.keyboard.press('Control+s');
    const d = await download;
    assert.match(d.suggestedFilename(), /\.brl$/);
    const text = fs.readFileSync(await saveDownload(d), 'utf8');
    assert.match(text, /^(#.*\n)*type 1\n/, 'a BRL type 1 file');
    const key = await page.evaluate(() => window.__lastKey);
    assert.equal(key.prevented, true, 'the browser\'s own Ctrl+S is prevented');
    assert.equal(await page.evaluate(() => window.bricklayer.unsavedChanges()), false, 'saved: no unsaved changes');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
