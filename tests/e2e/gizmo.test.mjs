// The transform gizmo on the selection (issue 10, thesis 6.3): arrows that move the selection
// by dragging, snapped to whole cubes while modelling and to the Drag snap step in
// post-processing, boxes that scale; one command per drag (one undo step), by mouse and by finger.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, menu, click, clickAt, press, nextFrames, stats, debug, project, screenshot, waitForWidget,
} from './helpers.mjs';

const gizmo = async (page) => (await debug(page)).gizmo;
const handle = (g, axis) => g.handles.find((h) => h.axis === axis);
const plus = (p, q) => p.map((v, i) => v + q[i]);
const state = (page) => page.evaluate(() => window.bricklayer.state());
const close = (a, b, what, tolerance = 1e-6) =>
  assert.ok(a.every((v, i) => Math.abs(v - b[i]) <= tolerance), `${what}: ${JSON.stringify(a)} is not ${JSON.stringify(b)}`);

// A mouse drag in steps, a frame each; `during` runs before the button is let go.
async function mouseDrag(page, from, to, { steps = 12, during } = {}) {
  await page.mouse.move(from.x, from.y);
  await nextFrames(page, 2);
  await page.mouse.down();
  await nextFrames(page, 2);
  for (let i = 1; i <= steps; ++i) {
    await page.mouse.move(from.x + (to.x - from.x) * i / steps, from.y + (to.y - from.y) * i / steps);
    await nextFrames(page, 1);
  }
  await nextFrames(page, 2);
  if (during) await during();
  await page.mouse.up();
  await nextFrames(page, 3);
}

// A model of one cube at the origin, its top face selected by a click in the view.
async function oneCubeSelected(page) {
  await page.evaluate(() => {
    window.bricklayer.run({ op: 'new' });
    window.bricklayer.run({ op: 'addCube', x: 0, y: 0, z: 0 });
    window.bricklayer.run({ op: 'setSelectMode', mode: 'face' });
  });
  await nextFrames(page, 3);
  assert.equal((await gizmo(page)).shown, false, 'no handles without a selection');
  const top = await project(page, [0.5, 1, 0.5]);
  await clickAt(page, top.x, top.y);
  const g = await gizmo(page);
  assert.equal(g.shown, true, 'handles on the selected cube');
  close(g.centre, [0.5, 0.5, 0.5], 'the handles stand at the cube\'s centre');
  assert.deepEqual(g.handles.map((h) => h.axis), ['x', 'y', 'z']);
  return g;
}

test('gizmo by mouse: the x arrow moves the cube by whole cubes in one undo step; empty space still orbits', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    const g = await oneCubeSelected(page);
    const x = handle(g, 'x');
    // Grab the arrow's middle; drag to where 3 units further along x is drawn.
    const from = await project(page, x.moveWorld);
    const to = await project(page, plus(x.moveWorld, [3, 0, 0]));
    assert.ok(Math.hypot(from.x - x.move.x, from.y - x.move.y) < 1.5, 'the debug state\'s grab point is on the arrow');
    await page.mouse.move(from.x, from.y);
    await nextFrames(page, 3);
    assert.equal((await gizmo(page)).hot, 'x move', 'hovering the arrow lights it');
    assert.equal((await debug(page)).statusShown, 'Drag to move along x; snaps to whole cubes');
    await screenshot(page, 'gizmo-hover-1280');

    const before = await state(page);
    const camera = (await debug(page)).camera;
    await mouseDrag(page, from, to, {
      during: async () => {
        const d = await debug(page);
        assert.equal(d.gizmo.dragging, true);
        assert.equal(d.gizmo.amount, 3, 'the drag would move by 3');
        assert.match(d.statusShown, /^Let go to move \+3 x/);
        assert.equal((await state(page)).revision, before.revision, 'nothing moves before the button is let go');
        await screenshot(page, 'gizmo-drag-1280');
      },
    });
    const s = await stats(page);
    assert.deepEqual([s.bbox.min, s.bbox.max], [[3, 0, 0], [4, 1, 1]], 'the cube moved by exactly 3 along x');
    const after = await state(page);
    assert.equal(after.revision, before.revision + 1, 'one change');
    assert.equal(after.undoLabel, 'Move', 'one Move command');
    assert.equal((await debug(page)).status, 'Moved 1 cube +x by 3');
    const cameraAfter = (await debug(page)).camera;
    assert.deepEqual([cameraAfter.yaw, cameraAfter.pitch], [camera.yaw, camera.pitch], 'a drag on a handle does not orbit');
    close((await gizmo(page)).centre, [3.5, 0.5, 0.5], 'the handles went with the cube');
    await screenshot(page, 'gizmo-moved-1280');

    await press(page, 'Control+z');
    const undone = await stats(page);
    assert.deepEqual([undone.bbox.min, undone.bbox.max], [[0, 0, 0], [1, 1, 1]], 'one undo brings it back');
    // (The selection went with the cubes and is gone with the undo: select the cube again.)
    const top = await project(page, [0.5, 1, 0.5]);
    await clickAt(page, top.x, top.y);

    // Backwards along y by less than half a cube moves nothing (and runs no command).
    const y = handle(await gizmo(page), 'y');
    const revision = (await state(page)).revision;
    await mouseDrag(page, await project(page, y.moveWorld), await project(page, plus(y.moveWorld, [0, -0.3, 0])));
    assert.equal((await state(page)).revision, revision, 'a drag shorter than half a cube changes nothing');
    assert.match((await debug(page)).status, /^Not moved/);

    // A drag that starts in empty space orbits as before (right button), and moves nothing.
    const vp = (await debug(page)).viewport;
    const yaw = (await debug(page)).camera.yaw;
    await page.mouse.move(vp.x + vp.w * 0.85, vp.y + vp.h * 0.8);
    await page.mouse.down({ button: 'right' });
    for (let i = 1; i <= 6; ++i) {
      await page.mouse.move(vp.x + vp.w * 0.85 - i * 20, vp.y + vp.h * 0.8);
      await nextFrames(page, 1);
    }
    await page.mouse.up({ button: 'right' });
    await nextFrames(page, 3);
    assert.notEqual((await debug(page)).camera.yaw, yaw, 'the empty view still orbits');
    assert.equal((await state(page)).revision, revision);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('gizmo in post-processing: arrows move by the snap step, boxes scale, one undo step each', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0 });
      bl.run({ op: 'enterPostProcessing', level: 0 });
      bl.run({ op: 'setSelectMode', mode: 'vertex' });
      bl.run({ op: 'selectAll' });
    });
    await nextFrames(page, 3);
    let g = await gizmo(page);
    assert.equal(g.shown, true);
    close(g.centre, [0.5, 0.5, 0.5], 'the centre of the selected vertices');
    assert.ok(g.handles.every((h) => h.scale), 'scale boxes at the arrows\' ends');
    assert.equal(g.snap, 0.1, 'Drag snap starts at 0.1');

    // 0.66 along z snaps to 0.7 (0.1 steps).
    let z = handle(g, 'z');
    await mouseDrag(page, await project(page, z.moveWorld), await project(page, plus(z.moveWorld, [0, 0, 0.66])));
    let s = await stats(page);
    close([...s.bbox.min, ...s.bbox.max], [0, 0, 0.7, 1, 1, 1.7], 'moved by 0.7 along z');
    assert.equal((await state(page)).undoLabel, 'Position');

    // Drag snap 0.25 (the Post-processing tab): 0.66 along x now lands at 0.75.
    await click(page, 'tab.post');
    await click(page, 'post.drag_snap');
    await click(page, 'post.drag_snap.0.25');
    assert.equal((await gizmo(page)).snap, 0.25);
    const x = handle(await gizmo(page), 'x');
    await page.mouse.move(...Object.values(await project(page, x.moveWorld)));
    await nextFrames(page, 3);
    assert.match((await debug(page)).statusShown, /^Drag to move along x; snaps to 0\.25/);
    await mouseDrag(page, await project(page, x.moveWorld), await project(page, plus(x.moveWorld, [0.66, 0, 0])));
    s = await stats(page);
    close([...s.bbox.min, ...s.bbox.max], [0.75, 0, 0.7, 1.75, 1, 1.7], 'moved by 0.75 along x');

    // The y box dragged from the axis end to twice as far from the centre: twice as tall.
    g = await gizmo(page);
    const y = handle(g, 'y');
    const far = plus(g.centre, [0, 2 * g.worldLength, 0]);
    await page.mouse.move(y.scale.x, y.scale.y);
    await nextFrames(page, 3);
    assert.equal((await gizmo(page)).hot, 'y scale');
    const revision = (await state(page)).revision;
    await mouseDrag(page, await project(page, y.scaleWorld), await project(page, far), {
      during: async () => {
        assert.equal((await gizmo(page)).amount, 2);
        await screenshot(page, 'gizmo-scale-drag-1280');
      },
    });
    s = await stats(page);
    close([...s.bbox.min, ...s.bbox.max], [0.75, -0.5, 0.7, 1.75, 1.5, 1.7], 'scaled by 2 along y about the centre', 1e-5);
    const after = await state(page);
    assert.equal(after.revision, revision + 1, 'one change');
    assert.equal(after.undoLabel, 'Scale');
    await screenshot(page, 'gizmo-post-1280');
    await press(page, 'Control+z');
    s = await stats(page);
    close([...s.bbox.min, ...s.bbox.max], [0.75, 0, 0.7, 1.75, 1, 1.7], 'one undo takes the scale back');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

for (const viewport of [{ width: 1024, height: 768 }, { width: 390, height: 844 }]) {
  test(`gizmo by finger, ${viewport.width} x ${viewport.height}: one finger on the arrow drags it, elsewhere it orbits`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const cdp = await page.context().newCDPSession(page);
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
      // The first move follows at once: a finger held still (slow software frames) would be a long press.
      const fingerDrag = async (from, to, during) => {
        await touch('touchStart', [{ x: from.x, y: from.y, id: 1 }]);
        for (let i = 1; i <= 10; ++i) {
          await touch('touchMove', [{ x: from.x + (to.x - from.x) * i / 10, y: from.y + (to.y - from.y) * i / 10, id: 1 }]);
          await nextFrames(page, 1);
        }
        await nextFrames(page, 2);
        if (during) await during();
        await touch('touchEnd', []);
        await nextFrames(page, 4);
      };
      await page.evaluate(() => {
        window.bricklayer.run({ op: 'new' });
        window.bricklayer.run({ op: 'addCube', x: 0, y: 0, z: 0 });
      });
      await nextFrames(page, 3);
      const top = await project(page, [0.5, 1, 0.5]);
      await page.touchscreen.tap(top.x, top.y);
      await nextFrames(page, 4);
      const g = await gizmo(page);
      assert.equal(g.shown, true, 'a tap selected the face; handles on its cube');
      const x = handle(g, 'x');
      const from = await project(page, x.moveWorld);
      const to = await project(page, plus(x.moveWorld, [3, 0, 0]));
      const vp = (await debug(page)).viewport;
      assert.ok(to.x > vp.x && to.x < vp.x + vp.w && to.y > vp.y && to.y < vp.y + vp.h, 'the drag ends in the view');
      const before = await state(page);
      const camera = (await debug(page)).camera;
      await fingerDrag(from, to, async () => {
        assert.equal((await gizmo(page)).amount, 3);
        await screenshot(page, `gizmo-finger-drag-${viewport.width}`);
      });
      const s = await stats(page);
      assert.deepEqual([s.bbox.min, s.bbox.max], [[3, 0, 0], [4, 1, 1]], 'the cube moved by exactly 3 along x');
      const after = await state(page);
      assert.equal(after.revision, before.revision + 1, 'one change');
      assert.equal(after.undoLabel, 'Move');
      const cameraAfter = (await debug(page)).camera;
      assert.deepEqual([cameraAfter.yaw, cameraAfter.pitch], [camera.yaw, camera.pitch], 'the finger on the arrow did not orbit');
      assert.equal(after.selectionRevision > before.selectionRevision, true, 'the selection went with the cubes');
      await screenshot(page, `gizmo-finger-moved-${viewport.width}`);

      // One finger in empty space orbits as before and moves nothing.
      const empty = { x: vp.x + vp.w * 0.5, y: vp.y + vp.h * 0.9 };
      await fingerDrag(empty, { x: empty.x - 150, y: empty.y });
      const orbited = await debug(page);
      assert.notEqual(orbited.camera.yaw, cameraAfter.yaw, `one finger elsewhere orbits (status: ${orbited.status}, popup: ${orbited.popupOpen})`);
      assert.equal((await state(page)).revision, after.revision, 'and changes nothing');
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}
