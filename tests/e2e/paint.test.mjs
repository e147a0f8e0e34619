// Painting on the real view (issue 10): a mouse stroke colours the faces it passes over and is one
// undo step, right drag still orbits; Fill stops at other colours; the eyedropper takes a face's
// colour; the palette's swatches make a colour current; by touch (tablet and phone) one finger
// paints and two fingers orbit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, click, clickAt, menu, press, tap, nextFrames, project, screenshot, rects, waitForWidget, debug, brlText, parseBrl,
} from './helpers.mjs';

const RED = [1, 0, 0, 1], BLUE = [0, 0, 1, 1];
const TOP = 5, FRONT = 1;  // face order of BRL lines: bottom, front, right, back, left, top

// A row of four grey cubes along x, opened as a file so that the view frames it.
async function openRow(page, n = 4) {
  await page.evaluate((count) => {
    const bl = window.bricklayer;
    bl.run({ op: 'new' });
    bl.run({ op: 'addCube', x: 0, y: 0, z: 0, nx: count });
    bl.open(bl.export('brl'), 'row.brl');
  }, n);
  for (let i = 0; i < 50 && !((await debug(page)).status || '').includes('row.brl'); ++i) await nextFrames(page, 2);
  await nextFrames(page, 3);
  return parseBrl(await brlText(page));
}

const cubesOf = async (page) => parseBrl(await brlText(page));
const faceColour = (cubes, cell, dir) => cubes.find((c) => c.cell.join() === cell.join()).faces[dir].color;
const state = (page) => page.evaluate(() => window.bricklayer.state());
const near = (a, b) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) < 1e-4);
// The faces whose colour differs between two parses of the model.
function changedFaces(before, after) {
  const out = [];
  for (const c of after) {
    const old = before.find((b) => b.cell.join() === c.cell.join());
    c.faces.forEach((f, d) => { if (!near(f.color, old.faces[d].color)) out.push(`${c.cell.join()}:${d}`); });
  }
  return out.sort();
}

// Opens the list with the paint tools and the palette: the toolbar's colour button (wide
// screens), a phone's Paint list, or on a portrait phone Select > Paint... .
async function openPaintList(page, byTouch) {
  const shown = await rects(page);
  const press1 = byTouch ? tap : click;
  if (shown.some((r) => r.id === 'paint.colour')) return press1(page, 'paint.colour');
  if (shown.some((r) => r.id === 'toolbar.paint')) return press1(page, 'toolbar.paint');
  await press1(page, 'toolbar.select');
  return press1(page, 'toolbar.paint_list');
}

// Turns a paint tool on by finger or mouse: the toolbar's button, or a phone's list.
async function chooseTool(page, toolbarId, itemId, byTouch) {
  if ((await rects(page)).some((r) => r.id === toolbarId)) return (byTouch ? tap : click)(page, toolbarId);
  await openPaintList(page, byTouch);
  return (byTouch ? tap : click)(page, itemId);
}

test('mouse: a paint stroke colours the faces it passes over, shows them while dragging, and is one undo step', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    const before = await openRow(page);
    await page.evaluate((c) => window.bricklayer.run({ op: 'setNewCube', color: c }), RED);
    await click(page, 'paint.brush');
    assert.equal((await debug(page)).paint.tool, 'brush');
    // The selection's move arrows give way to the brush: a stroke may start anywhere.
    await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[0, 0, 0]] }));
    await nextFrames(page, 3);
    assert.equal((await debug(page)).gizmo.shown, false, 'no gizmo while the brush is on');
    await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    await nextFrames(page, 2);
    const revisionBefore = (await state(page)).revision;

    // Right drag orbits and paints nothing.
    const yaw = (await debug(page)).camera.yaw;
    const mid = await project(page, [2, 1, 0.5]);
    await page.mouse.move(mid.x, mid.y);
    await page.mouse.down({ button: 'right' });
    for (let i = 1; i <= 6; ++i) { await page.mouse.move(mid.x + i * 10, mid.y); await nextFrames(page, 1); }
    await page.mouse.up({ button: 'right' });
    await nextFrames(page, 3);
    assert.notEqual((await debug(page)).camera.yaw, yaw, 'a right drag orbits with the brush on');
    assert.equal((await state(page)).revision, revisionBefore, 'and paints nothing');

    // A left drag along the tops of the row.
    const a = await project(page, [0.5, 1, 0.5]), b = await project(page, [3.5, 1, 0.5]);
    await page.mouse.move(a.x, a.y);
    await nextFrames(page, 2);
    await page.mouse.down();
    await nextFrames(page, 2);
    const steps = 12;
    for (let i = 1; i <= steps; ++i) {
      await page.mouse.move(a.x + (b.x - a.x) * i / steps, a.y + (b.y - a.y) * i / steps);
      await nextFrames(page, 1);
      if (i === steps / 2) {
        // Half way: what it passed over is coloured already, and the stroke is still one step.
        const halfway = await cubesOf(page);
        assert.ok(near(faceColour(halfway, [0, 0, 0], TOP), RED), 'the first top is red while the drag goes on');
        assert.ok(near(faceColour(halfway, [3, 0, 0], TOP), before[3].faces[TOP].color), 'the last one not yet');
        assert.equal((await debug(page)).paint.stroke, true);
        await screenshot(page, 'paint-stroke-dragging-1280');
      }
    }
    await page.mouse.up();
    await nextFrames(page, 3);
    const after = await cubesOf(page);
    assert.deepEqual(changedFaces(before, after), ['0,0,0:5', '1,0,0:5', '2,0,0:5', '3,0,0:5'], 'exactly the four tops');
    const s = await state(page);
    assert.equal(s.undoLabel, 'Paint 4 faces', 'one undo step for the stroke');
    assert.equal((await debug(page)).paint.stroke, false, 'the stroke ended with the release');
    assert.match((await debug(page)).status, /^Painted 4 faces/);
    await page.mouse.move(5, 790);  // no hover highlight in the picture
    await nextFrames(page, 3);
    await screenshot(page, 'paint-stroke-done-1280');
    await press(page, 'Control+z');
    assert.deepEqual(changedFaces(before, await cubesOf(page)), [], 'one undo restores every face');
    assert.equal((await state(page)).undoLabel, 'Open row.brl', 'and only the stroke was undone');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('mouse: fill stops at other colours, the eyedropper takes a colour, the palette makes one current', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await openRow(page, 3);
    // The middle cube red all round: the two ends are apart.
    await page.evaluate((c) => window.bricklayer.run({
      op: 'paint', color: c, faces: [[1, 0, 0, 'top'], [1, 0, 0, 'bottom'], [1, 0, 0, 'front'], [1, 0, 0, 'back']],
    }), RED);
    const before = await cubesOf(page);
    await page.evaluate((c) => window.bricklayer.run({ op: 'setNewCube', color: c }), BLUE);
    // Fill from the Edit menu, then a click on the first cube's top.
    await menu(page, 'menu.Edit', 'paint.fill_item');
    assert.equal((await debug(page)).paint.tool, 'fill');
    const top0 = await project(page, [0.5, 1, 0.5]);
    await page.mouse.move(top0.x, top0.y);
    await nextFrames(page, 3);
    await screenshot(page, 'paint-fill-hover-1280');  // the region it will colour, highlighted
    await clickAt(page, top0.x, top0.y);
    const filled = await cubesOf(page);
    assert.deepEqual(changedFaces(before, filled), ['0,0,0:0', '0,0,0:1', '0,0,0:3', '0,0,0:4', '0,0,0:5'],
      'the first cube\'s five open faces, not the red band nor the far end');
    assert.equal((await state(page)).undoLabel, 'Fill 5 faces');
    await press(page, 'Control+z');
    assert.deepEqual(changedFaces(before, await cubesOf(page)), [], 'one undo restores them');
    await press(page, 'Control+Shift+z');

    // The eyedropper (key I) on the red band: red becomes the current colour, and a recent one.
    await press(page, 'i');
    assert.equal((await debug(page)).paint.tool, 'eyedropper');
    const band = await project(page, [1.5, 1, 0.5]);
    await clickAt(page, band.x, band.y);
    let d = await debug(page);
    assert.ok(near(d.paint.color, RED), `the current colour is the band's red (${d.paint.color})`);
    assert.ok(near(d.paint.recentColors[0], RED), 'the newest recent colour');
    assert.ok(near(d.paint.recentColors[1], BLUE), 'after the fill\'s blue');
    assert.equal((await state(page)).undoLabel, 'Fill 5 faces', 'picking a colour is no edit');

    // The palette (Paint tab): the model's colours, each once; a click on one makes it current.
    await click(page, 'tab.paint');
    await nextFrames(page, 2);
    d = await debug(page);
    const grey = filled[2].faces[TOP].color;
    assert.equal(d.paint.modelColors.length, 3, `grey, red and blue in the model (${JSON.stringify(d.paint.modelColors)})`);
    const greyIndex = d.paint.modelColors.findIndex((c) => near(c, grey));
    assert.ok(greyIndex >= 0, 'the grey is among them');
    const swatches = (await rects(page)).filter((r) => r.id.startsWith('palette.model.'));
    assert.equal(swatches.length, 3, 'a swatch each');
    await screenshot(page, 'paint-palette-1280');
    await click(page, `palette.model.${greyIndex}`);
    assert.ok(near((await debug(page)).paint.color, grey), 'the swatch made grey current');
    await waitForWidget(page, 'palette.recent.0');
    await click(page, 'palette.recent.1');  // blue, from the fill
    assert.ok(near((await debug(page)).paint.color, BLUE), 'a recent colour made current');
    // The same tool twice turns it off; the tools exclude build mode.
    await press(page, 'i');
    assert.equal((await debug(page)).paint.tool, 'none');
    await press(page, 'p');
    await press(page, 'b');
    d = await debug(page);
    assert.equal(d.paint.tool, 'none', 'build mode turned the brush off');
    assert.equal(d.buildMode, true);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

for (const { name, viewport } of [
  { name: 'tablet 1024 x 768', viewport: { width: 1024, height: 768 } },
  { name: 'phone 390 x 844', viewport: { width: 390, height: 844 } },
]) {
  test(`touch, ${name}: one finger paints a stroke (one undo step), two fingers orbit, a tap fills`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const cdp = await page.context().newCDPSession(page);
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
      const vp0 = (await debug(page)).viewport;
      await page.touchscreen.tap(vp0.x + vp0.w / 2, vp0.y + vp0.h - 30);  // a finger: a touch screen from now on
      await nextFrames(page, 4);
      const before = await openRow(page);
      await page.evaluate((c) => window.bricklayer.run({ op: 'setNewCube', color: c }), RED);
      await chooseTool(page, 'paint.brush', 'paint.brush_item', true);
      assert.equal((await debug(page)).paint.tool, 'brush');
      await screenshot(page, `paint-touch-toolbar-${viewport.width}`);

      // Two fingers dragging together orbit (and paint nothing).
      const revision = (await state(page)).revision;
      const yaw = (await debug(page)).camera.yaw;
      const vp = (await debug(page)).viewport;
      const cx = vp.x + vp.w / 2, cy = vp.y + vp.h * 0.8;
      await touch('touchStart', [{ x: cx - 40, y: cy, id: 1 }, { x: cx + 40, y: cy, id: 2 }]);
      for (let i = 1; i <= 6; ++i) {
        await nextFrames(page, 1);
        await touch('touchMove', [{ x: cx - 40 + i * 8, y: cy, id: 1 }, { x: cx + 40 + i * 8, y: cy, id: 2 }]);
      }
      await nextFrames(page, 1);
      await touch('touchEnd', []);
      await nextFrames(page, 4);
      // Back where it was, so that the row's projection holds for the stroke.
      await touch('touchStart', [{ x: cx - 40 + 48, y: cy, id: 1 }, { x: cx + 40 + 48, y: cy, id: 2 }]);
      const yawTurned = (await debug(page)).camera.yaw;
      for (let i = 1; i <= 6; ++i) {
        await nextFrames(page, 1);
        await touch('touchMove', [{ x: cx - 40 + 48 - i * 8, y: cy, id: 1 }, { x: cx + 40 + 48 - i * 8, y: cy, id: 2 }]);
      }
      await nextFrames(page, 1);
      await touch('touchEnd', []);
      await nextFrames(page, 4);
      assert.notEqual(yawTurned, yaw, 'two fingers orbit while the brush is on');
      assert.equal((await state(page)).revision, revision, 'and paint nothing');

      // One finger along the tops.
      const a = await project(page, [0.5, 1, 0.5]), b = await project(page, [3.5, 1, 0.5]);
      await touch('touchStart', [{ x: a.x, y: a.y, id: 1 }]);
      const steps = 12;
      for (let i = 1; i <= steps; ++i) {
        await nextFrames(page, 1);
        await touch('touchMove', [{ x: a.x + (b.x - a.x) * i / steps, y: a.y + (b.y - a.y) * i / steps, id: 1 }]);
        if (i === steps / 2) await screenshot(page, `paint-touch-stroke-${viewport.width}`);
      }
      await nextFrames(page, 2);
      await touch('touchEnd', []);
      await nextFrames(page, 4);
      const after = await cubesOf(page);
      assert.deepEqual(changedFaces(before, after), ['0,0,0:5', '1,0,0:5', '2,0,0:5', '3,0,0:5'], 'exactly the four tops');
      assert.equal((await state(page)).undoLabel, 'Paint 4 faces', 'one undo step');
      assert.equal((await debug(page)).popupOpen, false, 'no long-press menu came up');
      await screenshot(page, `paint-touch-done-${viewport.width}`);
      await page.evaluate(() => window.bricklayer.undo());
      assert.deepEqual(changedFaces(before, await cubesOf(page)), [], 'undo restores them');

      // A tap with Fill colours the whole (one-coloured) row.
      await chooseTool(page, 'paint.fill', 'paint.fill_item', true);
      assert.equal((await debug(page)).paint.tool, 'fill');
      const front = await project(page, [1.5, 0.5, 1]);
      await page.touchscreen.tap(front.x, front.y);
      await nextFrames(page, 4);
      const filled = await cubesOf(page);
      assert.equal(changedFaces(before, filled).length, 18, 'a row of four has 18 open faces');
      assert.ok(near(faceColour(filled, [1, 0, 0], FRONT), RED));
      // The palette, by finger: the toolbar's colour button, or a phone's list.
      await openPaintList(page, true);
      await waitForWidget(page, 'palette.model.0');
      await screenshot(page, `paint-touch-palette-${viewport.width}`);
      const shown = await rects(page);
      const swatches = shown.filter((r) => r.id.startsWith('palette.model.') || r.id.startsWith('palette.recent.'));
      assert.equal(swatches.filter((r) => r.id.startsWith('palette.model.')).length, 2, 'grey (the hidden faces) and red in the model');
      for (const r of [...swatches, shown.find((w) => w.id === 'palette.custom')])
        assert.ok(r.h >= 43.5 && r.x >= 0 && r.x + r.w <= viewport.width, `${r.id} finger-sized and on the screen (${JSON.stringify(r)})`);
      const greyIndex = (await debug(page)).paint.modelColors.findIndex((c) => near(c, before[0].faces[TOP].color));
      await tap(page, `palette.model.${greyIndex}`);
      assert.ok(near((await debug(page)).paint.color, before[0].faces[TOP].color), 'a tap on a swatch made its colour current');
      assert.equal((await debug(page)).popupOpen, false, 'and closed the list, back to painting');
      assert.deepEqual(await page.evaluate(() => [scrollX, scrollY, visualViewport.scale]), [0, 0, 1]);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}
