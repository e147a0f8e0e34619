// File > Export...: driven by mouse (1280 x 800) and by finger (390 x 844, 1024 x 768). STL with
// one cube = 10 mm (the downloaded bytes: +Z up, 10 per cube), OBJ with linear MTL colours read
// back by three.js's OBJLoader + MTLLoader, the selection only (its cube count), the dialog's
// memory of its choices across a reload, and every control on the screen.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { MTLLoader } from 'three/examples/jsm/loaders/MTLLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import {
  openEditor, click, tap, rects, stats, debug, screenshot, saveDownload, nextFrames, waitForWidget, typeInto, parseBrl,
} from './helpers.mjs';

const srgbToLinear = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
const inside = (r, w, h) => r.x >= -0.5 && r.y >= -0.5 && r.x + r.w <= w + 0.5 && r.y + r.h <= h + 0.5;

// Waits for `count` downloads started by `action`.
async function downloadsOf(page, action, count = 1) {
  const got = [];
  const done = new Promise((resolve) => {
    page.on('download', function onDownload(d) {
      got.push(d);
      if (got.length === count) { page.off('download', onDownload); resolve(); }
    });
  });
  await action();
  await Promise.race([done, new Promise((_, reject) => setTimeout(() => reject(new Error('no download')), 15000))]);
  return got;
}

// Binary STL -> { triangles, min, max }.
function stlBox(file) {
  const b = fs.readFileSync(file);
  const n = b.readUInt32LE(80);
  assert.equal(b.length, 84 + 50 * n, 'binary STL size');
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let t = 0; t < n; ++t)
    for (let v = 0; v < 3; ++v)
      for (let k = 0; k < 3; ++k) {
        const x = b.readFloatLE(84 + 50 * t + 12 + 12 * v + 4 * k);
        min[k] = Math.min(min[k], x);
        max[k] = Math.max(max[k], x);
      }
  return { triangles: n, min, max };
}

// Every control of the dialog on the screen and none over another (rects are clipped to the
// window, so a control cut off at its edge is narrower than it should be: see the callers).
function checkLayout(controls, W, H) {
  assert.deepEqual(controls.filter((r) => !inside(r, W, H)).map((r) => `${r.id} ${r.x},${r.y} ${r.w}x${r.h}`), [], 'the dialog fits the screen');
  const overlaps = [];
  for (const a of controls)
    for (const b of controls)
      if (a.id < b.id && a.x < b.x + b.w - 1 && b.x < a.x + a.w - 1 && a.y < b.y + b.h - 1 && b.y < a.y + a.h - 1)
        overlaps.push(`${a.id} / ${b.id}`);
  assert.deepEqual(overlaps, [], 'no control over another');
  const widthOf = (id) => controls.find((r) => r.id === id).w;
  assert.ok(widthOf('export.selection') > widthOf('export.whole'), 'the Selection only choice is whole');
}

const size = (lo, hi) => hi.map((h, i) => h - lo[i]);
const near = (a, b, tol = 1e-3) => a.every((x, i) => Math.abs(x - b[i]) <= tol * Math.max(1, Math.abs(b[i])));

// The controls the pointer (mouse or finger) uses, by id.
function driver(page, finger) {
  return { press: finger ? (id) => tap(page, id) : (id) => click(page, id) };
}

async function openDialog(page, use) {
  await use.press('menu.File');
  await use.press('file.export_dialog');
  await waitForWidget(page, 'export.ok');
  await nextFrames(page, 3);  // an auto-sized window is measured on its first frame, then placed
}

async function choose(page, use, combo, item) {
  await use.press(combo);
  try {
    await waitForWidget(page, item, 5000);
    await nextFrames(page, 3);  // the list, too, is measured before it is placed
  } catch (e) {
    await screenshot(page, `export-dialog-missing-${item}`);
    throw e;
  }
  await use.press(item);
}

// One cube = 10 mm, STL: the downloaded file is the model turned +Z up, 10 numbers per cube.
async function exportStl10mm(page, use, finger) {
  const s = await stats(page);
  await openDialog(page, use);
  await choose(page, use, 'export.format', 'export.format.stl');
  if (finger) {
    await tap(page, 'export.scale');  // the page's own text field (the on-screen keyboard)
    await page.keyboard.press('Control+A');
    await page.keyboard.type('10');
    await page.keyboard.press('Enter');
    await nextFrames(page, 3);
  } else {
    await typeInto(page, 'export.scale', '10');
  }
  assert.equal((await rects(page)).find((r) => r.id === 'export.scale').value, '10.000');
  await use.press('export.unit_mm');
  const [stl] = await downloadsOf(page, () => use.press('export.ok'));
  assert.match(stl.suggestedFilename(), /\.stl$/);
  const box = stlBox(await saveDownload(stl, `dialog-${finger ? 'finger' : 'mouse'}.stl`));
  assert.equal(box.triangles, s.triangles);
  const model = size(s.bbox.min, s.bbox.max);  // +Y up, one cube = 1
  assert.ok(near(size(box.min, box.max), [10 * model[0], 10 * model[2], 10 * model[1]]),
    `STL size ${size(box.min, box.max)} is the model's ${model} x 10, turned +Z up`);
  assert.ok(!(await rects(page)).some((r) => r.id === 'export.ok'), 'the dialog closed after exporting');
}

test('export dialog by mouse: STL at 10 mm per cube, OBJ with linear MTL in three.js, the selection only', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const use = driver(page, false);
    await openDialog(page, use);
    const W = 1280, H = 800;
    const controls = (await rects(page)).filter((r) => r.id.startsWith('export.'));
    checkLayout(controls, W, H);
    for (const id of ['export.format', 'export.level', 'export.scale', 'export.unit_mm', 'export.unit_cm', 'export.unit_m',
      'export.up_y', 'export.up_z', 'export.whole', 'export.selection', 'export.name', 'export.ok', 'export.cancel'])
      assert.ok(controls.some((r) => r.id === id), `${id} is in the dialog`);
    await screenshot(page, '60-export-dialog-1280x800');
    await use.press('export.cancel');

    await exportStl10mm(page, use, false);

    // The dialog remembers the last choices (STL, 10 mm) across a reload of the page: its
    // Export at once writes the same STL.
    const before = await stats(page);
    await page.reload();
    await page.evaluate(() => window.bricklayerReady);
    await waitForWidget(page, 'menu.File');
    await openDialog(page, use);
    const shown = await rects(page);
    assert.equal(shown.find((r) => r.id === 'export.scale').value, '10.000', 'the scale is remembered');
    assert.ok(!shown.some((r) => r.id === 'export.linear_colours'), 'STL is the format remembered (no colour choice)');
    const [again] = await downloadsOf(page, () => use.press('export.ok'));
    assert.match(again.suggestedFilename(), /\.stl$/);
    const box = stlBox(await saveDownload(again, 'dialog-remembered.stl'));
    const model = size(before.bbox.min, before.bbox.max);
    assert.ok(near(size(box.min, box.max), [10 * model[0], 10 * model[2], 10 * model[1]]), 'the remembered 10 mm, +Z up');

    // A stored value this version cannot read is ignored: the defaults come back.
    await page.evaluate(() => localStorage.setItem('bricklayer.export', '{"format":"obj","scale":-3}'));
    await page.reload();
    await page.evaluate(() => window.bricklayerReady);
    await waitForWidget(page, 'menu.File');
    await openDialog(page, use);
    assert.equal((await rects(page)).find((r) => r.id === 'export.scale').value, '1.000', 'a bad stored value gives the defaults');
    await use.press('export.cancel');

    // OBJ with linear colours.
    await openDialog(page, use);
    await choose(page, use, 'export.format', 'export.format.obj');
    await use.press('export.linear_colours');
    await screenshot(page, '61-export-dialog-obj');
    const files = await downloadsOf(page, () => use.press('export.ok'), 2);
    const byExt = Object.fromEntries(files.map((d) => [path.extname(d.suggestedFilename()), d]));
    const objText = fs.readFileSync(await saveDownload(byExt['.obj'], 'dialog-linear.obj'), 'utf8');
    const mtlText = fs.readFileSync(await saveDownload(byExt['.mtl'], 'dialog-linear.mtl'), 'utf8');
    assert.ok(!/^Tr /m.test(mtlText), 'no Tr lines');

    // The editor's colours (sRGB) from the document itself.
    const cubes = parseBrl(new TextDecoder().decode(await page.evaluate(() => window.bricklayer.export('brl', { subdiv: 0 }))));
    const editorColours = cubes.flatMap((c) => c.faces.map((f) => f.color));
    // three.js's MTLLoader reads Kd as sRGB and converts it to its linear working space
    // (ColorManagement.colorSpaceToWorking(..., SRGBColorSpace)): a linear Kd is converted once more.
    const creator = new MTLLoader().parse(mtlText, '');
    creator.preload();
    const names = Object.keys(creator.materialsInfo);
    assert.ok(names.length > 0, 'materials in the MTL');
    for (const name of names) {
      const kd = creator.materialsInfo[name].kd.map(Number);
      const source = editorColours.find((c) => near(kd, c.slice(0, 3).map(srgbToLinear), 1e-5));
      assert.ok(source, `${name}: Kd ${kd} is the sRGB->linear transfer of an editor colour`);
      const m = creator.create(name);
      assert.ok(near([m.color.r, m.color.g, m.color.b], kd.map(srgbToLinear), 1e-5), `${name}: three.js shows Kd as sRGB`);
      const d = Number(creator.materialsInfo[name].d);
      assert.equal(Number(creator.materialsInfo[name].illum), d < 1 ? 4 : 2, `${name}: illum for d = ${d}`);
      assert.equal(m.transparent, d < 1);
    }
    const group = new OBJLoader().setMaterials(creator).parse(objText);
    let vertices = 0;
    group.traverse((o) => {
      if (!o.isMesh) return;
      vertices += o.geometry.attributes.position.count;
      for (const mat of [].concat(o.material)) assert.ok(names.includes(mat.name), `mesh material ${mat.name} from the MTL`);
    });
    assert.equal(vertices, 3 * (await stats(page)).triangles, 'OBJLoader reads every triangle');

    // The selection only: two cubes, in BRL at level 0 (the cubes themselves).
    const two = cubes.slice(0, 2).map((c) => c.cell);
    await page.evaluate((cells) => window.bricklayer.run({ op: 'select', cubes: cells }), two);
    await openDialog(page, use);
    await choose(page, use, 'export.format', 'export.format.brl');
    await choose(page, use, 'export.level', 'export.level.0');
    await use.press('export.selection');
    const [brl] = await downloadsOf(page, () => use.press('export.ok'));
    const picked = parseBrl(fs.readFileSync(await saveDownload(brl, 'dialog-selection.brl'), 'utf8'));
    assert.deepEqual(picked.map((c) => c.cell).sort(), two.sort(), 'the two selected cubes, nothing else');

    // Nothing selected: a clear message in the dialog, which stays open.
    await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    await openDialog(page, use);
    await use.press('export.ok');
    assert.match((await debug(page)).status, /nothing is selected/);
    assert.ok((await rects(page)).some((r) => r.id === 'export.ok'), 'the dialog stays open');
    await screenshot(page, '62-export-dialog-error');
    await use.press('export.whole');
    await use.press('export.cancel');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

for (const viewport of [{ width: 390, height: 844 }, { width: 1024, height: 768 }]) {
  const { width: W, height: H } = viewport;
  test(`export dialog by finger at ${W} x ${H}: every control on the screen, STL at 10 mm per cube`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const use = driver(page, true);
      await openDialog(page, use);
      await choose(page, use, 'export.format', 'export.format.obj');  // the tallest: with the MTL choice
      const controls = (await rects(page)).filter((r) => r.id.startsWith('export.'));
      assert.ok(controls.some((r) => r.id === 'export.linear_colours'));
      checkLayout(controls, W, H);
      for (const r of controls.filter((c) => ['export.ok', 'export.format', 'export.scale'].includes(c.id)))
        assert.ok(r.h >= 40, `${r.id} is finger-sized (${r.h} px high)`);
      await screenshot(page, `63-export-dialog-${W}x${H}`);
      // FBX has the linear colour choice too; glTF leaves no choice of up axis.
      await choose(page, use, 'export.format', 'export.format.fbx');
      assert.ok((await rects(page)).some((r) => r.id === 'export.linear_colours'), 'FBX: colours for Blender');
      await choose(page, use, 'export.format', 'export.format.glb');
      await use.press('export.up_z');
      checkLayout((await rects(page)).filter((r) => r.id.startsWith('export.')), W, H);
      await screenshot(page, `64-export-dialog-glb-${W}x${H}`);
      await use.press('export.cancel');
      await exportStl10mm(page, use, true);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}
