// A phone by finger: the layout gives the view most of the screen (one toolbar row whose groups
// open as lists, the panel as a bottom sheet in portrait or a drawer in landscape, folded away at
// first) and every control stays reachable on the screen; number fields bring up the on-screen
// keyboard through the page's own text field; a long press that drags on selects a rectangle;
// Multi-select lets taps add to the selection.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, tap, tapTool, nextFrames, stats, project, screenshot, waitForWidget, rects, debug } from './helpers.mjs';

const inside = (r, w, h) => r.x >= -0.5 && r.y >= -0.5 && r.x + r.w <= w + 0.5 && r.y + r.h <= h + 0.5;
const offScreen = (list, w, h) => list.filter((r) => !inside(r, w, h)).map((r) => `${r.id} ${r.x},${r.y} ${r.w}x${r.h}`);

for (const viewport of [{ width: 390, height: 844 }, { width: 360, height: 740 }, { width: 844, height: 390 }]) {
  const { width: W, height: H } = viewport;
  test(`phone ${W} x ${H}: the view gets the screen, and every group and the panel open on it`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await nextFrames(page, 4);
      const vp = (await debug(page)).viewport;
      assert.ok(vp.w >= W - 1, `the view is as wide as the screen (${vp.w} of ${W})`);
      // A menu bar and one toolbar row above it (two on the narrowest phones), the status line below.
      assert.ok(vp.y <= (W < 380 ? 170 : 110), `the toolbar is short (the view starts at ${vp.y})`);
      assert.ok(vp.h >= H - vp.y - 32, `the view takes the rest of the height (${vp.h} of ${H})`);
      let shown = await rects(page);
      assert.deepEqual(offScreen(shown, W, H), [], 'nothing is cut off');
      for (const id of ['toolbar.add', 'toolbar.select', 'toolbar.move', 'build.toggle', 'extrude', 'layout.panel', 'toolbar.undo', 'toolbar.redo'])
        assert.ok(shown.some((r) => r.id === id), `${id} is on the screen`);
      await screenshot(page, `30-phone-${W}x${H}`);

      // Add: its list, a cube, and the list on the screen.
      await tap(page, 'menu.File');
      await tap(page, 'file.new');
      await tapTool(page, 'addcube.add');
      assert.equal((await stats(page)).cubes, 1, 'Add from the list added a cube');
      shown = await rects(page);
      assert.deepEqual(offScreen(shown, W, H), [], 'the Add list fits the screen');
      await tap(page, 'addcube.batch');
      shown = await rects(page);
      for (const id of ['addcube.nx', 'addcube.ny', 'addcube.nz', 'addcube.add']) assert.ok(shown.some((r) => r.id === id), `${id} in the batch list`);
      assert.deepEqual(offScreen(shown, W, H), [], 'and with the batch counts');
      await screenshot(page, `31-phone-add-${W}x${H}`);
      await tap(page, 'addcube.batch');
      await nextFrames(page, 6);
      const d = await debug(page);
      assert.equal(d.statusShown, d.status, `a lifted finger hovers nothing: no tip of the button it left ("${d.statusShown}")`);
      await tap(page, 'toolbar.add');  // folds the list away

      // Select: the modes as a list; Body selects whole cubes.
      await tapTool(page, 'mode.body');
      assert.equal((await page.evaluate(() => window.bricklayer.run({ op: 'selectAll' }))).ok, true);
      await nextFrames(page, 3);
      assert.equal((await rects(page)).find((r) => r.id === 'toolbar.select') !== undefined, true);
      // Move: the list's +X moves the selected cube.
      await tapTool(page, 'move.+x');
      const moved = await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[1, 0, 0]] }));
      assert.equal(moved.selected, 1, 'the cube moved to x = 1');
      await tap(page, 'toolbar.move');
      await tapTool(page, 'mode.face');

      // The panel: a bottom sheet (portrait) or a drawer (landscape) whose controls work.
      await tap(page, 'layout.panel');
      const vp2 = (await debug(page)).viewport;
      const image = await waitForWidget(page, 'preview.image');
      if (H > W) {
        assert.ok(image.y >= vp2.y + vp2.h - 1 && vp2.w >= W - 1, 'portrait: the panel is a sheet under the view');
        assert.ok(vp2.h >= (H - 140) * 0.4, `and the view keeps a good part of the screen (${vp2.h})`);
      } else {
        assert.ok(image.x >= vp2.x + vp2.w - 1 && vp2.h >= vp.h - 1, 'landscape: the panel is a drawer beside the view');
        assert.ok(vp2.w >= W * 0.5, `and the view keeps most of the width (${vp2.w})`);
      }
      shown = await rects(page);
      assert.deepEqual(offScreen(shown, W, H), [], 'the open panel fits the screen');
      await tap(page, 'preview.sphere');
      assert.deepEqual((await page.evaluate(() => window.bricklayer.stats())).cubes, 1);
      await screenshot(page, `32-phone-panel-${W}x${H}`);
      await tap(page, 'layout.panel');
      assert.ok(!(await rects(page)).some((r) => r.id === 'preview.image'), 'Panel folds it away again');
      assert.ok((await debug(page)).viewport.w >= W - 1);
      assert.deepEqual(await page.evaluate(() => [scrollX, scrollY, visualViewport.scale]), [0, 0, 1], 'the page never scrolled or zoomed');
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

test('phone: a number field brings up the on-screen keyboard (the page\'s own field), and Enter, Escape or a tap elsewhere ends it', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 390, height: 844 }, hasTouch: true });
  try {
    const field = () => page.evaluate(() => {
      const box = document.getElementById('bl-field'), input = document.getElementById('bl-field-input');
      return { shown: !box.hidden, focused: document.activeElement === input, inputMode: input.inputMode, value: input.value };
    });
    const valueOf = async (id) => (await rects(page)).find((r) => r.id === id).value;
    await tap(page, 'menu.File');
    await tap(page, 'file.new');
    await tapTool(page, 'addcube.x');
    let f = await field();
    assert.ok(f.shown && f.focused, 'a tap on x focuses a real text field over it (the keyboard comes up)');
    assert.equal(f.inputMode, 'numeric');
    assert.equal(f.value, '0', 'holding the field\'s value');
    await page.keyboard.type('4');
    await nextFrames(page, 3);
    assert.equal(await valueOf('addcube.x'), '4', 'what is typed reaches the editor\'s field as it is typed');
    // The sign key: -4.
    await tap(page, 'addcube.x');
    await page.evaluate(() => document.querySelector('.bl-field-sign').dispatchEvent(new MouseEvent('mousedown', { bubbles: true, cancelable: true })));
    await nextFrames(page, 3);
    assert.equal(await valueOf('addcube.x'), '-4', 'the sign key makes it negative');
    assert.ok((await field()).focused, 'and leaves the keyboard up');
    await page.keyboard.press('Enter');
    await nextFrames(page, 3);
    f = await field();
    assert.ok(!f.shown && !f.focused, 'Enter ends the typing: the field goes and the keyboard closes');
    await screenshot(page, '33-phone-typed');
    await tap(page, 'addcube.add');
    const at = await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[-4, 0, 0]] }));
    assert.equal(at.selected, 1, 'Add placed the cube at the typed x = -4');

    // Escape puts the old value back.
    await tap(page, 'addcube.y');
    await page.keyboard.type('9');
    await nextFrames(page, 2);
    await page.keyboard.press('Escape');
    await nextFrames(page, 3);
    assert.equal(await valueOf('addcube.y'), '0', 'Escape restored y');
    assert.equal((await page.evaluate(() => window.bricklayer.state())).canRedo, false);
    // A tap elsewhere (here: Add) keeps what was typed and ends it; the editor's keyboard
    // shortcuts never saw the digit.
    await tap(page, 'addcube.z');
    await page.keyboard.type('2');
    await tap(page, 'addcube.add');
    f = await field();
    assert.ok(!f.shown && !f.focused, 'a tap elsewhere ends the typing');
    assert.equal(await valueOf('addcube.z'), '2');
    assert.equal((await page.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[-4, 0, 2]] }))).selected, 1,
      'and the tap that ended it used the typed value');
    assert.equal((await debug(page)).textInput, false, 'the editor is not left in a text field');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('phone: a long press that drags on selects a rectangle; Multi-select makes taps add', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 390, height: 844 }, hasTouch: true });
  try {
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
    // How many elements are selected (adding nothing to the selection answers with its size).
    const selected = async () => (await page.evaluate(() => window.bricklayer.run({ op: 'select', add: true, faces: [] }))).selected;
    await tap(page, 'menu.File');
    await tap(page, 'file.new');
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 0, y: 0, z: 0, nx: 3, ny: 1, nz: 3 }));
    await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'face' }));
    await nextFrames(page, 4);
    const before = await page.evaluate(() => window.bricklayer.stats());
    // Held still, then dragged over the whole model.
    const corners = [];
    for (const x of [0, 3]) for (const y of [0, 1]) for (const z of [0, 3]) corners.push(await project(page, [x, y, z]));
    const from = { x: Math.min(...corners.map((p) => p.x)) - 20, y: Math.min(...corners.map((p) => p.y)) - 20 };
    const to = { x: Math.max(...corners.map((p) => p.x)) + 20, y: Math.max(...corners.map((p) => p.y)) + 20 };
    await touch('touchStart', [{ ...from, id: 1 }]);
    for (let i = 0; i < 40 && !(await rects(page)).some((r) => r.id === 'context.extrude'); ++i) await nextFrames(page, 2);
    assert.ok((await rects(page)).some((r) => r.id === 'context.extrude'), 'the long press opened the menu');
    for (let i = 1; i <= 12; ++i) {
      await touch('touchMove', [{ x: from.x + (to.x - from.x) * i / 12, y: from.y + (to.y - from.y) * i / 12, id: 1 }]);
      await nextFrames(page, 1);
    }
    assert.ok(!(await rects(page)).some((r) => r.id === 'context.extrude'), 'dragging on closes the menu');
    await screenshot(page, '34-phone-rectangle');
    await touch('touchEnd', []);
    await nextFrames(page, 4);
    const n = await selected();
    assert.ok(n >= 9, `the rectangle selected the faces in sight (${n})`);
    assert.deepEqual({ ...(await page.evaluate(() => window.bricklayer.stats())), selected: 0 }, { ...before, selected: 0 }, 'and changed no cube');
    assert.equal((await debug(page)).popupOpen, false, 'no menu is left open');

    // Taps: one face, then another replaces it; with Multi-select the next one adds.
    await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    // Faces clear of the selection's move arrows: a finger on an arrow grabs it (the handle comes
    // first, as in Blender), and with (0.5, 1, 0.5) selected too the y arrow stands over that face.
    const t1 = await project(page, [2.5, 1, 0.5]), t2 = await project(page, [2.5, 1, 2.5]);
    await page.touchscreen.tap(t1.x, t1.y);
    await nextFrames(page, 4);
    await page.touchscreen.tap(t2.x, t2.y);
    await nextFrames(page, 4);
    assert.equal(await selected(), 1, 'a tap replaces the selection');
    await tapTool(page, 'mode.multi');
    await page.touchscreen.tap(t1.x, t1.y);
    await nextFrames(page, 4);
    assert.equal(await selected(), 2, 'with Multi-select a tap adds');
    await page.touchscreen.tap(t1.x, t1.y);
    await nextFrames(page, 4);
    assert.equal(await selected(), 1, 'and a tap on a selected face takes it away');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
