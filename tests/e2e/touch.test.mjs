// Touch gestures of a tablet and a phone (multi-touch through the DevTools protocol's
// Input.dispatchTouchEvent): a two-finger tap undoes, a three-finger tap redoes, a long press on a
// face opens the context menu beside the finger and a tap on Extrude extrudes, and the toolbar
// carries Undo and Redo when there is no keyboard.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, tap, tapTool, menu, nextFrames, stats, project, screenshot, waitForWidget, rects, brlText, parseBrl } from './helpers.mjs';

for (const { name, viewport } of [
  { name: 'tablet 1024 x 768', viewport: { width: 1024, height: 768 } },
  { name: 'phone 390 x 844', viewport: { width: 390, height: 844 } },
]) {
  test(`touch gestures, ${name}`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const cdp = await page.context().newCDPSession(page);
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
      // A tap of n fingers side by side around (x, y), all still.
      const tapFingers = async (n, x, y) => {
        const points = Array.from({ length: n }, (_, i) => ({ x: x + (i - (n - 1) / 2) * 40, y, id: i + 1 }));
        await touch('touchStart', points);
        await nextFrames(page, 1);
        await touch('touchEnd', []);
        await nextFrames(page, 4);
      };
      await tap(page, 'menu.File');
      await tap(page, 'file.new');
      await tapTool(page, 'addcube.add');
      assert.equal((await stats(page)).cubes, 1, 'a cube added by a tap');
      // A phone's Add list stays open for the next cube; a tap on its button folds it away.
      if ((await rects(page)).some((r) => r.id === 'toolbar.add')) await tap(page, 'toolbar.add');
      const vp = (await page.evaluate(() => window.bricklayer._debug())).viewport;
      const empty = { x: vp.x + vp.w * 0.5, y: vp.y + vp.h * 0.85 };  // below the cube, room for three fingers

      await tapFingers(2, empty.x, empty.y);
      assert.equal((await stats(page)).cubes, 0, 'a two-finger tap undid the add');
      await tapFingers(3, empty.x, empty.y);
      assert.equal((await stats(page)).cubes, 1, 'a three-finger tap redid it');
      assert.equal((await page.evaluate(() => window.bricklayer.state())).canRedo, false);

      // Long press on the cube's top face: the menu, and the face under the finger selected.
      const top = await project(page, [0.5, 1, 0.5]);
      await touch('touchStart', [{ x: top.x, y: top.y, id: 1 }]);
      for (let i = 0; i < 40 && !(await rects(page)).some((r) => r.id === 'context.extrude'); ++i) await nextFrames(page, 2);
      await touch('touchEnd', []);
      await nextFrames(page, 3);
      await waitForWidget(page, 'context.extrude');
      const menuBox = (await rects(page)).find((r) => r.id === 'context');
      assert.ok(!(top.x >= menuBox.x && top.x <= menuBox.x + menuBox.w && top.y >= menuBox.y && top.y <= menuBox.y + menuBox.h),
        'the menu opens beside the finger, not under it');
      assert.ok(menuBox.x >= 0 && menuBox.y >= 0 && menuBox.x + menuBox.w <= viewport.width && menuBox.y + menuBox.h <= viewport.height,
        `and on the screen (${JSON.stringify(menuBox)})`);
      assert.equal((await stats(page)).cubes, 1, 'lifting the finger pressed nothing');
      await screenshot(page, `17-long-press-${viewport.width}`);
      await tap(page, 'context.extrude');
      assert.equal((await stats(page)).cubes, 2, 'Extrude from the long-press menu made a cube');

      // The toolbar's Undo and Redo, there for a finger.
      await tap(page, 'toolbar.undo');
      assert.equal((await stats(page)).cubes, 1, 'the toolbar Undo');
      await tap(page, 'toolbar.redo');
      assert.equal((await stats(page)).cubes, 2, 'the toolbar Redo');
      // A one-finger tap still selects (it is no gesture): on the new cube's top.
      const top2 = await project(page, [0.5, 2, 0.5]);
      await page.touchscreen.tap(top2.x, top2.y);
      await nextFrames(page, 4);
      assert.equal((await stats(page)).cubes, 2);
      await screenshot(page, `18-touch-toolbar-${viewport.width}`);
      // The page itself never scrolled or zoomed under the fingers.
      assert.deepEqual(await page.evaluate(() => [scrollX, scrollY, visualViewport.scale]), [0, 0, 1]);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

test('touch: a finger drag over the side panel scrolls it (landscape phone 844 x 390)', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 844, height: 390 }, hasTouch: true });
  try {
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
    await page.touchscreen.tap(200, 300);  // a finger in the view: finger-sized controls from now on
    await nextFrames(page, 4);
    await tap(page, 'layout.panel');  // a phone's panel is folded away at first: the drawer
    // On the preview picture (a picture, not a control); the controls below it are out of sight.
    const image = await waitForWidget(page, 'preview.image');
    assert.ok(!(await rects(page)).some((r) => r.id === 'tab.faceform'), 'the tabs are out of sight at first');
    const before = await page.evaluate(() => window.bricklayer.stats());
    const x = image.x + image.w / 2, y0 = image.y + image.h / 2;
    await touch('touchStart', [{ x, y: y0, id: 1 }]);
    for (let i = 1; i <= 10; ++i) {
      await nextFrames(page, 1);
      await touch('touchMove', [{ x, y: y0 - i * 30, id: 1 }]);
    }
    await nextFrames(page, 2);
    await touch('touchEnd', []);
    await nextFrames(page, 4);
    const after = (await rects(page)).find((r) => r.id === 'preview.image');
    assert.ok(!after || after.y + after.h < image.y + image.h - 40, `the panel scrolled up (picture bottom ${image.y + image.h} -> ${after && after.y + after.h})`);
    assert.ok((await rects(page)).some((r) => r.id === 'tab.faceform'), 'what was below came into view');
    assert.deepEqual(await page.evaluate(() => window.bricklayer.stats()), before, 'scrolling changed nothing');
    await screenshot(page, '19-panel-scrolled-844x390');

    // A drag up or down that begins on a slider scrolls the panel and leaves the slider alone; a
    // drag sideways on it drags the slider.
    const drag = async (from, dx, dy) => {
      await touch('touchStart', [{ ...from, id: 1 }]);
      for (let i = 1; i <= 8; ++i) {
        await nextFrames(page, 1);
        await touch('touchMove', [{ x: from.x + dx * i / 8, y: from.y + dy * i / 8, id: 1 }]);
      }
      await nextFrames(page, 2);
      await touch('touchEnd', []);
      await nextFrames(page, 4);
    };
    const nextCubeFaceFactor = async () => {
      await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 40, y: 0, z: 0 }));
      const cube = parseBrl(await brlText(page)).find((c) => c.cell.join() === '40,0,0');
      await page.evaluate(() => window.bricklayer.undo());
      return cube.faces[0].factors[0];
    };
    await drag({ x: image.x + image.w / 2, y: image.y + 10 }, 0, 240);  // back to the top
    const slider = await waitForWidget(page, 'preview.face');
    const sliderBefore = await nextCubeFaceFactor();
    await drag({ x: slider.x + slider.w * 0.2, y: slider.y + slider.h / 2 }, 0, -120);
    const moved = (await rects(page)).find((r) => r.id === 'preview.face');
    assert.ok(!moved || moved.y < slider.y - 40, 'a drag up from the slider scrolled the panel');
    assert.equal(await nextCubeFaceFactor(), sliderBefore, 'and left the slider\'s value alone');
    await drag({ x: image.x + image.w / 2, y: image.y + 10 }, 0, 240);
    const slider2 = await waitForWidget(page, 'preview.face');
    // (The recorded box holds the label too: the slider's own bar is its left part.)
    await drag({ x: slider2.x + slider2.w * 0.5, y: slider2.y + slider2.h / 2 }, -slider2.w * 0.45, 0);
    const dragged = await nextCubeFaceFactor();
    assert.ok(dragged < sliderBefore - 0.2, `a drag sideways moved the slider (${sliderBefore} -> ${dragged})`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
void menu;

// Hit targets for a finger: at least 44 CSS px high on a touch screen (tablet landscape and
// portrait), and the mouse size again when View > Control size says Mouse.
test('touch: controls are at least 44 px high for a finger; View > Control size > Mouse shrinks them', async () => {
  for (const viewport of [{ width: 1024, height: 768 }, { width: 768, height: 1024 }]) {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await page.touchscreen.tap(viewport.width / 2, viewport.height / 2);  // a finger: a touch screen
      await nextFrames(page, 4);
      const vp = (await page.evaluate(() => window.bricklayer._debug())).viewport;
      // What a panel's edge clips shows only in part: leave it out.
      const whole = (list) => list.filter((r) => r.id !== 'status' && r.y + r.h < vp.y + vp.h - 1);
      const small = (list) => whole(list).filter((r) => r.h < 43.5).map((r) => `${r.id} ${r.h}`);
      const listed = whole(await rects(page));
      assert.ok(listed.length > 25, `many controls listed (${listed.length})`);
      assert.deepEqual(small(listed), [], `every control is 44 px high at ${viewport.width} x ${viewport.height}`);
      await tap(page, 'menu.File');
      assert.deepEqual(small((await rects(page)).filter((r) => r.id.startsWith('file.'))), [], 'and the File menu\'s items');
      await screenshot(page, `20-finger-sized-${viewport.width}x${viewport.height}`);
      await tap(page, 'menu.View');
      await tap(page, 'view.controls');
      await tap(page, 'view.controls_mouse');
      await nextFrames(page, 4);
      const add = (await rects(page)).find((r) => r.id === 'addcube.add');
      assert.ok(add && add.h < 30, `View > Control size > Mouse: mouse-sized again (Add ${add && add.h} px)`);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  }
});
