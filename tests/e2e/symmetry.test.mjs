// Symmetry mode through the UI: turned on from the toolbar (or Edit > Symmetry on an upright
// phone), every add, build click and extrude in the view makes its mirror image too, one undo
// takes both away, and the plane is drawn in the view. By mouse at 1280 x 800, by finger at
// 1024 x 768 and 390 x 844.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, click, tap, tapTool, menu, press, stats, debug, rects, nextFrames, waitForWidget, clickAt, project,
  screenshot, meanColour, brlText, parseBrl,
} from './helpers.mjs';

const state = (page) => page.evaluate(() => window.bricklayer.state());
const cells = async (page) => parseBrl(await brlText(page)).map((c) => c.cell.join(',')).sort();

// How much redder than blue a small square of the view is around a world point (the x plane is red).
async function redness(page, p) {
  const s = await project(page, p);
  const vp = (await debug(page)).viewport;
  assert.ok(s.x > vp.x + 8 && s.x < vp.x + vp.w - 8 && s.y > vp.y + 8 && s.y < vp.y + vp.h - 8, `(${p}) is in the view`);
  const [r, , b] = await meanColour(page, { x: s.x - 4, y: s.y - 4, w: 8, h: 8 });
  return r - b;
}

// Opens a toolbar list by finger and waits for one of its items. (A tap whose touch start and end
// reach the app in one frame can go unseen by ImGui: then it is tapped once more.)
async function openListByFinger(page, opener, item) {
  for (let attempt = 0; attempt < 2; ++attempt) {
    await tap(page, opener);
    for (let i = 0; i < 10; ++i) {
      const r = (await rects(page)).find((w) => w.id === item);
      if (r) return r;
      await nextFrames(page, 1);
    }
  }
  return waitForWidget(page, item);
}

// Every named control lies on the screen.
async function assertOnScreen(page, viewport, prefix) {
  const shown = (await rects(page)).filter((r) => r.id.startsWith(prefix));
  assert.ok(shown.length > 0, `controls ${prefix}* are shown`);
  for (const r of shown)
    assert.ok(r.x >= 0 && r.y >= 0 && r.x + r.w <= viewport.width + 0.5 && r.y + r.h <= viewport.height + 0.5,
      `${r.id} is on the screen (${JSON.stringify(r)})`);
}

test('symmetry by mouse: the toolbar turns it on, adds, build clicks and extrudes are mirrored, one undo each', async () => {
  const viewport = { width: 1280, height: 800 };
  const { browser, page, errors } = await openEditor({ viewport, deviceScaleFactor: 1 });  // reads the view's colours
  try {
    await menu(page, 'menu.File', 'file.new');
    // The view is still framed on the example model around the origin: the plane x = 0 runs through its middle.
    const planePoint = [0, 1.5, 0.5];  // above where the cubes will be
    await page.mouse.move(5, 790);
    await nextFrames(page, 3);
    const before = await redness(page, planePoint);

    await click(page, 'toolbar.symmetry');
    await click(page, 'symmetry.x.toggle');
    let d = await debug(page);
    assert.deepEqual(d.symmetry, { x: 0 }, 'mirrored in x = 0');
    assert.deepEqual((await state(page)).symmetry, { x: 0 });
    assert.equal(d.status, 'Symmetry on: x = 0');
    assert.equal(d.symmetryPlanes.length, 1);
    await assertOnScreen(page, viewport, 'symmetry.');
    await screenshot(page, 'symmetry-menu-1280');
    await press(page, 'Escape');  // closes the list
    await page.mouse.move(5, 790);
    await nextFrames(page, 3);
    const after = await redness(page, planePoint);
    assert.ok(after > before + 8, `the plane tints the view red where it is (red - blue ${before.toFixed(1)} -> ${after.toFixed(1)})`);

    // Add (toolbar) at (0, 0, 0): its mirror is (-1, 0, 0).
    await click(page, 'addcube.add');
    assert.deepEqual(await cells(page), ['-1,0,0', '0,0,0']);
    assert.match((await debug(page)).status, /^Added a cube at \(0, 0, 0\) and 1 mirrored cube$/);

    // Build mode: a click on the top of (0, 0, 0) places (0, 1, 0) and its mirror (-1, 1, 0).
    await press(page, 'b');
    const top = await project(page, [0.5, 1, 0.5]);
    await clickAt(page, top.x, top.y);
    assert.deepEqual(await cells(page), ['-1,0,0', '-1,1,0', '0,0,0', '0,1,0']);
    await press(page, 'b');

    // Select the right face of (0, 0, 0) in the view and extrude it: (1, 0, 0) and (-2, 0, 0).
    await page.evaluate(() => window.bricklayer.run({ op: 'setSelectMode', mode: 'face' }));
    const right = await project(page, [1, 0.5, 0.5]);
    await clickAt(page, right.x, right.y);
    assert.equal((await debug(page)).status, '1 selected');
    await click(page, 'extrude');
    assert.deepEqual(await cells(page), ['-1,0,0', '-1,1,0', '-2,0,0', '0,0,0', '0,1,0', '1,0,0']);
    const s = await stats(page);
    assert.ok(s.closed && s.manifold && s.oriented);
    await page.mouse.move(5, 790);
    await nextFrames(page, 3);
    await screenshot(page, 'symmetry-1280x800');

    // Each undo takes an edit and its mirror image away together.
    await press(page, 'Control+z');
    assert.equal((await debug(page)).status, 'Undo: Extrude (mirrored)');
    assert.equal((await stats(page)).cubes, 4);
    await press(page, 'Control+z');
    assert.equal((await stats(page)).cubes, 2);
    await press(page, 'Control+z');
    assert.equal((await stats(page)).cubes, 0);

    // Off again: an add is one cube, the plane is gone.
    await click(page, 'toolbar.symmetry');
    await click(page, 'symmetry.off');
    assert.deepEqual((await debug(page)).symmetry, {});
    assert.deepEqual((await debug(page)).symmetryPlanes, []);
    await click(page, 'addcube.add');
    assert.deepEqual(await cells(page), ['0,0,0']);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('symmetry by finger, tablet 1024 x 768: Centre puts the plane through the cube, taps extrude both ways', async () => {
  const viewport = { width: 1024, height: 768 };
  const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
  try {
    await tap(page, 'menu.File');
    await tap(page, 'file.new');
    await tapTool(page, 'addcube.add');
    assert.equal((await stats(page)).cubes, 1, 'symmetry off: one cube');
    const toggle = await openListByFinger(page, 'toolbar.symmetry', 'symmetry.x.centre');
    assert.ok(toggle.h >= 43.5, `the list's buttons are finger-sized (${toggle.h} px)`);
    await tap(page, 'symmetry.x.centre');
    assert.deepEqual((await debug(page)).symmetry, { x: 0.5 }, 'the plane through the middle of the cube');
    await assertOnScreen(page, viewport, 'symmetry.');
    await tap(page, 'toolbar.symmetry');  // folds the list away

    // A tap on the cube's right face selects it; Extrude adds (1, 0, 0) and its mirror (-1, 0, 0).
    const right = await project(page, [1, 0.5, 0.5]);
    await page.touchscreen.tap(right.x, right.y);
    await nextFrames(page, 4);
    await tap(page, 'extrude');
    assert.deepEqual(await cells(page), ['-1,0,0', '0,0,0', '1,0,0']);
    await screenshot(page, 'symmetry-1024x768-touch');
    // The toolbar's Undo takes both.
    await tap(page, 'toolbar.undo');
    assert.deepEqual(await cells(page), ['0,0,0']);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('symmetry by finger, phone 390 x 844: Edit > Symmetry, a tap adds two cubes', async () => {
  const viewport = { width: 390, height: 844 };
  const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
  try {
    await tap(page, 'menu.File');
    await tap(page, 'file.new');
    await tap(page, 'menu.Edit');
    await tap(page, 'edit.symmetry');
    await tap(page, 'edit.symmetry_z.toggle');
    assert.deepEqual((await debug(page)).symmetry, { z: 0 });
    await assertOnScreen(page, viewport, 'edit.symmetry_');
    await screenshot(page, 'symmetry-390-menu');
    await tap(page, 'status');  // a tap outside closes the menu
    await nextFrames(page, 3);
    // The phone's toolbar keeps one row.
    assert.ok((await debug(page)).viewport.y <= 110, 'the toolbar is still one row');
    await tapTool(page, 'addcube.add');
    assert.deepEqual(await cells(page), ['0,0,-1', '0,0,0']);
    if ((await rects(page)).some((r) => r.id === 'toolbar.add')) await tap(page, 'toolbar.add');
    await nextFrames(page, 3);
    await screenshot(page, 'symmetry-390x844-touch');
    await tap(page, 'toolbar.undo');
    assert.equal((await stats(page)).cubes, 0, 'one undo takes both');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
