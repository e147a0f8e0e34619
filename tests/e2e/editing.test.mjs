// What a new user's walk through the editor found broken next to the two crashing buttons:
// the Batch and Build buttons, a status bar that never said what an edit did, a mirror that
// made detached copies, post-processing fields that did not show the selection, a side panel
// cut off at 800 px, and an editor that froze silently when it stopped.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, click, hover, menu, press, typeInto, stats, debug, rects, nextFrames, waitForWidget,
  meanColour, clickAt, screenshot, project,
} from './helpers.mjs';

const status = async (page) => (await debug(page)).status;

// A post-processing number field has - and + buttons and a label beside it: type into its left part.
async function typeIntoField(page, id, text) {
  await click(page, id, { dx: 0.15 });
  await page.keyboard.press('Control+A');
  await page.keyboard.type(String(text), { delay: 20 });
  await page.keyboard.press('Enter');
  await nextFrames(page, 3);
}

test('Batch adds a block of cubes; Build toggles build mode; the toolbar keeps its colours', async () => {
  const { browser, page, errors } = await openEditor({ deviceScaleFactor: 1 });  // reads the toolbar's colours
  try {
    await menu(page, 'menu.File', 'file.new');
    // The Batch button shows the count fields and stays alive (it used to pop a colour it never pushed).
    await click(page, 'addcube.batch');
    assert.equal((await debug(page)).batch, true, 'batch mode is on');
    await typeInto(page, 'addcube.nx', 3);
    await typeInto(page, 'addcube.ny', 2);
    await typeInto(page, 'addcube.nz', 1);
    await click(page, 'addcube.add');
    let s = await stats(page);
    assert.equal(s.cubes, 6, 'a 3 x 2 x 1 batch');
    assert.ok(s.closed && s.manifold && s.oriented);
    assert.match(await status(page), /^Added 6 cubes \(3 x 2 x 1\) from \(0, 0, 0\)$/);
    const before = await rects(page);
    await click(page, 'addcube.batch');
    assert.equal((await debug(page)).batch, false, 'batch mode is off again');
    const later = await rects(page);
    assert.ok(later.find((r) => r.id === 'addcube.nx').disabled, 'the count fields are greyed out');
    // Batch moves no control: every toolbar control stays where it was.
    for (const r of before.filter((b) => /^(addcube|mode|move|build|extrude|paint|toolbar)\./.test(b.id))) {
      const a = later.find((x) => x.id === r.id);
      assert.deepEqual([a.x, a.y, a.w, a.h], [r.x, r.y, r.w, r.h], `${r.id} stays where it was`);
    }

    // The colour of an inactive select-mode button, before build mode.
    const vertexButton = await waitForWidget(page, 'mode.vertex');
    await page.mouse.move(5, 790);  // nothing hovered
    await nextFrames(page, 3);
    const plain = await meanColour(page, vertexButton);
    // B turns build mode on; the Build button turns it off again.
    await press(page, 'b');
    assert.equal((await debug(page)).buildMode, true);
    await click(page, 'build.toggle');
    assert.equal((await debug(page)).buildMode, false, 'the Build button leaves build mode');
    await click(page, 'build.toggle');
    assert.equal((await debug(page)).buildMode, true, 'and enters it');
    await click(page, 'build.toggle');
    await page.mouse.move(5, 790);
    await nextFrames(page, 3);
    const after = await meanColour(page, vertexButton);
    const distance = Math.hypot(...plain.map((v, i) => v - after[i]));
    assert.ok(distance < 8, `inactive buttons keep their colour (was ${plain.map(Math.round)}, now ${after.map(Math.round)})`);
    await screenshot(page, 'editing-batch-build');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('the status bar says what each edit did, and the hint fits beside the counters at 1280 px', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await menu(page, 'menu.File', 'file.new');
    assert.equal(await status(page), 'New model');
    await click(page, 'addcube.add');
    assert.equal(await status(page), 'Added a cube at (0, 0, 0)');
    // Pick the top face in the view, extrude it, delete the new cube, undo.
    await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'face' }));
    const top = await project(page, [0.5, 1, 0.5]);
    await clickAt(page, top.x, top.y);
    assert.equal(await status(page), '1 selected');
    await click(page, 'extrude');
    assert.equal(await status(page), 'Extruded 1 face: 1 cube added');
    await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'body' }));
    await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[0, 1, 0]] }));
    await press(page, 'Delete');
    assert.equal(await status(page), 'Deleted 1 cube');
    await press(page, 'Control+z');
    assert.equal(await status(page), 'Undo: Delete cube');
    await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[0, 0, 0]] }));
    await click(page, 'move.+x');
    assert.equal(await status(page), 'Moved 1 cube +x by 1');
    await menu(page, 'menu.Edit', 'edit.undo');
    assert.equal(await status(page), 'Undo: Move');
    // A JS API call is reported too, and a failure in red.
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 0, y: 0, z: 0 }));
    await nextFrames(page, 2);
    const d = await debug(page);
    assert.match(d.status, /^addCube: cell \(0, 0, 0\) is already occupied/);
    assert.equal(d.statusIsError, true);

    // The view's hint with what is under the pointer, fully shown at 1280 px.
    await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    const side = await project(page, [0.5, 0.5, 1]);
    await page.mouse.move(side.x, side.y);
    await nextFrames(page, 3);
    const h = await debug(page);
    assert.match(h.statusShown, /^Cube \(0, 0, 0\), front face/);
    assert.match(h.statusShown, /F frames$/, 'the whole hint');
    assert.equal(h.statusClipped, false, 'nothing of it is cut off');
    await screenshot(page, 'editing-status-hint');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('mirror attaches the copy to the selection by default and shows the plane while choosing', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 3, y: 0, z: 0 });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0 });
      bl.run({ op: 'setSelectMode', mode: 'body' });
      bl.run({ op: 'select', cubes: [[3, 0, 0]] });
    });
    await click(page, 'menu.Edit');
    await click(page, 'edit.mirror');
    await hover(page, 'edit.mirror_plus_x');
    await nextFrames(page, 2);
    assert.deepEqual((await debug(page)).mirrorPreview, { axis: 'x', plane: 4 }, 'the +X side plane is shown');
    await screenshot(page, 'editing-mirror-plane');
    await click(page, 'edit.mirror_plus_x');
    let s = await stats(page);
    assert.equal(s.cubes, 3);
    assert.equal(s.shells, 2, 'the copy at x = 4 is attached to the cube at x = 3 (the cube at 0 stands apart)');
    assert.equal(await status(page), 'Mirrored 1 cube about x = 4');
    assert.equal((await debug(page)).mirrorPreview, null, 'the plane goes with the menu');
    // The world plane from the view's context menu, and a typed coordinate.
    await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[3, 0, 0]] }));
    const c = await project(page, [3.5, 0.5, 1]);
    await clickAt(page, c.x, c.y, { button: 'right' });
    await click(page, 'context.mirror');
    await click(page, 'context.mirror_world_x');
    s = await stats(page);
    assert.equal(s.cubes, 4);
    assert.equal(s.bbox.min[0], -4, 'the world-plane copy of x = 3 is at x = -4');
    await click(page, 'menu.Edit');
    await click(page, 'edit.mirror');
    await typeInto(page, 'edit.mirror_at', 10);
    await hover(page, 'edit.mirror_at_x');
    assert.deepEqual((await debug(page)).mirrorPreview, { axis: 'x', plane: 10 });
    await click(page, 'edit.mirror_at_x');
    s = await stats(page);
    assert.equal(s.cubes, 5);
    assert.equal(s.bbox.max[0], 17, 'x = 3 mirrored about x = 10 lands at 16');
    assert.ok(s.closed && s.manifold && s.oriented);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('post-processing: the absolute fields show the selection, the relative ones reset after a move', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0, nx: 2 });
      bl.run({ op: 'enterPostProcessing', level: 0 });
      bl.run({ op: 'setSelectMode', mode: 'vertex' });
      bl.run({ op: 'selectAll' });
    });
    await click(page, 'tab.post');
    let f = (await debug(page)).postFields;
    assert.deepEqual(f.centre, [1, 0.5, 0.5], 'the centre of the whole model');
    // y absolute: the field shows the centre's y.
    await click(page, 'post.rel_y');
    f = (await debug(page)).postFields;
    assert.deepEqual(f.relative, [true, false, true]);
    assert.equal(f.values[1], 0.5, 'the absolute y field shows the selection centre');
    await click(page, 'post.rel_y');
    // A relative move by 1.5 on x; the field is 0 again afterwards, the centre moved.
    await typeIntoField(page, 'post.x', 1.5);
    assert.equal((await debug(page)).postFields.values[0], 1.5);
    await click(page, 'post.move');
    f = (await debug(page)).postFields;
    assert.equal(f.values[0], 0, 'the relative x field is reset after the move');
    assert.deepEqual(f.centre, [2.5, 0.5, 0.5]);
    const s = await stats(page);
    assert.deepEqual(s.bbox.min, [1.5, 0, 0]);
    assert.match(await status(page), /^Moved 12 vertices \(relative\)$/);
    // A new selection: the absolute fields follow it.
    await click(page, 'post.rel_z');
    await page.evaluate(() => window.bricklayer.run({ op: 'select', vertices: [0] }));
    await nextFrames(page, 3);
    f = (await debug(page)).postFields;
    assert.equal(f.values[2], f.centre[2], 'the absolute z field shows the new selection');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('at 800 px height the side panel scrolls and Scale selection is fully reachable', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'enterPostProcessing', level: 0 });
      bl.run({ op: 'setSelectMode', mode: 'face' });
      bl.run({ op: 'selectAll' });
    });
    await click(page, 'tab.post');
    const statusBar = (await rects(page)).find((r) => r.id === 'status');
    const panel = (await rects(page)).find((r) => r.id === 'tab.post');
    await page.mouse.move(panel.x + 20, 600);
    for (let i = 0; i < 10; ++i) {
      await page.mouse.wheel(0, 120);
      await nextFrames(page, 2);
    }
    const button = await waitForWidget(page, 'post.scale');
    const full = (await rects(page)).find((r) => r.id === 'post.scale');
    assert.ok(full.h >= 15, `the button is not cut (h ${full.h})`);
    assert.ok(full.y + full.h <= statusBar.y - 12, `room between the button (bottom ${full.y + full.h}) and the status bar (${statusBar.y})`);
    await screenshot(page, 'editing-panel-800');
    const before = (await stats(page)).bbox;
    await typeIntoField(page, 'post.scale_x', 2);
    await click(page, 'post.scale');
    const after = (await stats(page)).bbox;
    assert.ok(after.max[0] - after.min[0] > (before.max[0] - before.min[0]) * 1.9, 'Scale selection scaled the model');
    assert.ok(button);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('when the editor stops, the page says so over the canvas and keeps the last autosave', async () => {
  const { browser, page } = await openEditor();
  try {
    // A trap of the wasm thrown out of the main loop, as a memory access out of bounds is.
    await page.evaluate(() => setTimeout(() => { throw new WebAssembly.RuntimeError('memory access out of bounds'); }, 0));
    await page.waitForFunction(() => !document.getElementById('overlay').classList.contains('hidden'));
    const text = await page.textContent('#status');
    assert.equal(text, 'Bricklayer stopped: memory access out of bounds. Reload to get your work back.');
    assert.ok(await page.isVisible('#bl-reload'), 'a Reload button');
    await screenshot(page, 'editor-stopped');
    const r = await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 9, y: 9, z: 9 }));
    assert.equal(r.ok, false);
    assert.match(r.error, /stopped/);
    assert.equal(await page.evaluate(() => window.bricklayer.unsavedChanges()), false, 'reloading is not held up');
  } finally {
    await browser.close();
  }
});
