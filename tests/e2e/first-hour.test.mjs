// What a new user tripped over in a first hour by finger (issue 27), each point by finger at a
// tablet's and a phone's size (and with a mouse where the mouse differs): the Export dialog acts
// only on its button; the sign key covers no other field; a drag in the colour picker does not
// orbit; a tap on a menu item focuses nothing beneath it; a tap on a move arrow is a tap on the
// face beneath; hints name buttons on a touch screen; the select mode that selects nothing says
// so, and Select none has a button; a first batch out of the view is framed; the selection shows
// on a face of its own red, and not while painting.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, tap, tapTool, click, clickAt, menu, nextFrames, stats, debug, rects, project, screenshot, waitForWidget, meanColour,
} from './helpers.mjs';

const sizes = [{ width: 1024, height: 768 }, { width: 390, height: 844 }];
const field = (page) => page.evaluate(() => {
  const box = document.getElementById('bl-field'), input = document.getElementById('bl-field-input');
  const r = box.getBoundingClientRect();
  return { shown: !box.hidden, focused: document.activeElement === input, value: input.value, x: r.x, y: r.y, w: r.width, h: r.height };
});
const state = (page) => page.evaluate(() => window.bricklayer.state());
const overlaps = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
const widget = async (page, id) => (await rects(page)).find((r) => r.id === id);

for (const viewport of sizes) {
  const { width: W, height: H } = viewport;

  test(`${W} x ${H} by finger: the Export dialog exports only from its button, not when the typing ends elsewhere`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const downloads = [];
      page.on('download', (d) => downloads.push(d.suggestedFilename()));
      await tap(page, 'menu.File');
      await tap(page, 'file.export_dialog');
      await waitForWidget(page, 'export.name');
      await tap(page, 'export.name');
      assert.ok((await field(page)).focused, 'the name field takes the keyboard');
      await page.keyboard.press('Control+a');
      await page.keyboard.type('house2');
      await nextFrames(page, 3);
      // A tap on the "mm" choice ends the typing (the field is left): it chooses mm, exports nothing.
      await tap(page, 'export.unit_mm');
      await nextFrames(page, 4);
      assert.equal((await field(page)).shown, false, 'the typing ended');
      assert.deepEqual(downloads, [], 'nothing was exported');
      assert.doesNotMatch((await debug(page)).status, /^Saved/);
      assert.ok(await widget(page, 'export.ok'), 'the dialog is still open');
      assert.equal((await widget(page, 'export.name')).value, 'house2', 'with the typed name');
      await screenshot(page, `first-hour-export-${W}x${H}`);
      // Its button exports, under the typed name.
      const download = page.waitForEvent('download');
      await tap(page, 'export.ok');
      assert.match((await download).suggestedFilename(), /^house2\./);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });

  test(`${W} x ${H} by finger: the sign key lies over no other control, and a tap on the next field types there`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await tap(page, 'menu.File');
      await tap(page, 'file.new');
      await tapTool(page, 'addcube.x');
      await page.keyboard.press('Control+a');
      await page.keyboard.type('3');
      await nextFrames(page, 3);
      const box = await field(page);
      assert.ok(box.shown && box.focused);
      const shown = await rects(page);
      const x = shown.find((r) => r.id === 'addcube.x');
      // (What lies under the field's own window, as the view under a phone's Add list, is covered anyway.)
      const covered = shown.filter((r) => r.id !== 'addcube.x' && r.layer >= x.layer && overlaps(r, { x: box.x + 0.5, y: box.y + 0.5, w: box.w - 1, h: box.h - 1 }));
      assert.deepEqual(covered.map((r) => r.id), [], `the typing box (${JSON.stringify(box)}) covers only addcube.x (${JSON.stringify(x)})`);
      // The next field, tapped: it is the one typed into now, and x keeps its sign.
      await tap(page, 'addcube.y');
      assert.equal((await widget(page, 'addcube.x')).value, '3', 'x kept what was typed, unsigned');
      await page.keyboard.press('Control+a');
      await page.keyboard.type('2');
      await page.keyboard.press('Enter');
      await nextFrames(page, 3);
      assert.equal((await widget(page, 'addcube.y')).value, '2', 'y took the typing');
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });

  test(`${W} x ${H} by finger: a tap on a menu item focuses no field beneath it; a drag in the colour picker does not orbit`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await tap(page, 'menu.File');
      await nextFrames(page, 2);
      // No item of the open menu lets a tap through to a field (the editor's own answer).
      const items = (await rects(page)).filter((r) => r.id.startsWith('file.'));
      assert.ok(items.length > 3);
      for (const r of items) {
        const reached = await page.evaluate(([x, y]) => window.bricklayer._fieldAt(x, y), [r.x + r.w / 2, r.y + r.h / 2]);
        assert.equal(reached, null, `a tap on ${r.id} reaches no field (${JSON.stringify(reached)})`);
      }
      await tap(page, 'file.new');
      assert.equal((await field(page)).shown, false, 'File > New opened no keyboard');
      assert.equal((await stats(page)).cubes, 0, 'and made a new model');

      // The colour picker (the next cube's colour): a finger drag inside it changes the colour
      // and leaves the camera where it was.
      if (W < 700) await tap(page, 'layout.panel');
      // The swatch is the left, square end of the control (its label follows).
      const swatch = await waitForWidget(page, 'preview.color');
      await page.touchscreen.tap(swatch.x + swatch.h / 2, swatch.y + swatch.h / 2);
      await nextFrames(page, 4);
      const windows = (await debug(page)).windows;
      const picker = windows.filter((w) => w.popup).at(-1);
      assert.ok(picker, `the picker is open: ${JSON.stringify(windows.map((w) => w.name))}`);
      await screenshot(page, `first-hour-picker-${W}x${H}`);
      const before = (await debug(page)).camera;
      const cdp = await page.context().newCDPSession(page);
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
      const y = picker.y + picker.h * 0.3, x0 = picker.x + picker.w * 0.15, x1 = picker.x + picker.w * 0.75;
      await touch('touchStart', [{ x: x0, y, id: 1 }]);
      for (let i = 1; i <= 8; ++i) {
        await touch('touchMove', [{ x: x0 + (x1 - x0) * i / 8, y, id: 1 }]);
        await nextFrames(page, 1);
      }
      await touch('touchEnd', []);
      await nextFrames(page, 4);
      const after = (await debug(page)).camera;
      assert.deepEqual([after.yaw, after.pitch, after.distance], [before.yaw, before.pitch, before.distance], 'the camera did not move');
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
  test(`${W} x ${H} by finger: the colour picker opens at any tap length and takes no colour from it; it fits, and hue, alpha, hex and the palette work by finger`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      const cdp = await page.context().newCDPSession(page);
      const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
      const colour = async () => (await debug(page)).paint.color;
      const pickerOpen = async () => (await rects(page)).some((r) => r.id === 'preview.color.picker');
      if (W < 700) await tap(page, 'layout.panel');
      const swatch = await waitForWidget(page, 'preview.color');
      const at = { x: swatch.x + swatch.w / 2, y: swatch.y + swatch.h / 2 };
      const start = await colour();
      // A tap of no length (press and release in one go) and one of 250 ms both open it, and
      // neither takes a colour from under the finger.
      for (const holdMs of [0, 250]) {
        await touch('touchStart', [{ ...at, id: 1 }]);
        if (holdMs) await page.waitForTimeout(holdMs);
        await touch('touchEnd', []);
        for (let i = 0; i < 20 && !(await pickerOpen()); ++i) await nextFrames(page, 1);
        assert.ok(await pickerOpen(), `a ${holdMs} ms tap opened the picker`);
        await nextFrames(page, 4);
        assert.deepEqual(await colour(), start, `the ${holdMs} ms tap that opened it took no colour`);
        await page.keyboard.press('Escape');
        await nextFrames(page, 4);
        assert.ok(!(await pickerOpen()), 'Escape closed it');
      }
      await page.touchscreen.tap(at.x, at.y);
      await waitForWidget(page, 'preview.color.picker');
      await nextFrames(page, 4);  // (placed on the screen by its size: it settles in a frame or two)
      const shown = await rects(page);
      const picker = shown.find((r) => r.id === 'preview.color.picker');
      // All of it on the screen: the square, both bars, the hex field and the palette.
      for (const r of shown.filter((c) => /^preview\.color\.picker|^palette\./.test(c.id)))
        assert.ok(r.x >= 0 && r.y >= 0 && r.x + r.w <= W && r.y + r.h <= H && !r.partly, `${r.id} is on the screen (${JSON.stringify(r)})`);
      assert.ok(shown.some((r) => r.id === 'palette.model.0'), 'the model\'s colours are there');
      await screenshot(page, `first-hour-colour-${W}x${H}`);
      // ImGui's picker: the saturation/value square, then the hue bar and the alpha bar, a
      // button's height wide each, a spacing apart.
      const bar = 44, gap = 8, sv = picker.w - 2 * (bar + gap);
      const tapAt = async (x, y) => {
        await page.touchscreen.tap(x, y);
        await nextFrames(page, 4);
      };
      await tapAt(picker.x + sv * 0.95, picker.y + sv * 0.05);  // saturated and bright
      const saturated = await colour();
      assert.ok(Math.max(...saturated.slice(0, 3)) - Math.min(...saturated.slice(0, 3)) > 0.6, `the square gave a saturated colour (${saturated})`);
      await tapAt(picker.x + sv + gap + bar / 2, picker.y + sv * 0.4);  // another hue
      const hued = await colour();
      assert.ok(hued.slice(0, 3).some((v, k) => Math.abs(v - saturated[k]) > 0.3), `the hue bar changed the hue (${saturated} -> ${hued})`);
      await tapAt(picker.x + sv + 2 * gap + bar * 1.5, picker.y + sv * 0.5);  // half transparent
      assert.ok(Math.abs((await colour())[3] - 0.5) < 0.1, `the alpha bar set alpha (${(await colour())[3]})`);
      // The hex field takes the on-screen keyboard (the page's own field over it).
      await tap(page, 'preview.color.picker.hex');
      const field = await page.evaluate(() => ({ shown: !document.getElementById('bl-field').hidden, focused: document.activeElement === document.getElementById('bl-field-input') }));
      assert.deepEqual(field, { shown: true, focused: true }, 'the hex field brings up the keyboard');
      await page.keyboard.press('Control+a');
      await page.keyboard.type('#33CC66');
      await page.keyboard.press('Enter');
      await nextFrames(page, 4);
      const typed = await colour();
      assert.deepEqual(typed.map((v) => Math.round(v * 255)), [0x33, 0xcc, 0x66, 255], `the typed colour (${typed})`);
      // A swatch of the palette makes its colour current and closes the popup.
      const model0 = (await debug(page)).paint.modelColors[0];
      await tap(page, 'palette.model.0');
      assert.deepEqual(await colour(), model0, 'the palette\'s first colour is current');
      assert.ok(!(await pickerOpen()), 'and the popup closed');
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

test('1024 x 768 by finger: a tap on a move arrow over a face is a tap on that face; hints name the buttons', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1024, height: 768 }, hasTouch: true });
  try {
    // A 3 x 3 floor, framed (it fills the view: the x arrow of a corner's top face lies over the
    // floor's faces), the corner's top face selected.
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0, nx: 3, nz: 3 });
      bl.run({ op: 'setSelectMode', mode: 'face' });
    });
    await page.keyboard.press('f');
    await page.evaluate(() => window.bricklayer.run({ op: 'select', faces: [[0, 0, 0, 'top']] }));
    await nextFrames(page, 4);
    const g = (await debug(page)).gizmo;
    assert.equal(g.shown, true, 'the arrows stand on the selection');
    const arrow = g.handles.find((h) => h.axis === 'x').move;
    const before = await state(page);
    await page.touchscreen.tap(arrow.x, arrow.y);
    await nextFrames(page, 4);
    const d = await debug(page);
    assert.doesNotMatch(d.status, /Not moved/, 'no drag was started');
    assert.equal((await state(page)).revision, before.revision, 'nothing moved');
    assert.notEqual((await state(page)).selectionRevision, before.selectionRevision, 'the tap selected');
    assert.equal(d.selected, 1, 'the face under the arrow, instead of the one before');

    // Hints on a touch screen name the buttons, not keys.
    await tap(page, 'build.toggle');
    assert.match((await debug(page)).status, /tap Build to leave/);
    await tap(page, 'build.toggle');
    await page.evaluate(() => window.bricklayer.run({ op: 'new' }));
    await nextFrames(page, 3);
    await screenshot(page, 'first-hour-empty-1024');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('mouse 1280 x 800: the mode that selects nothing says what it does, Select none clears; a first batch out of the view is framed', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await click(page, 'mode.face');
    await page.evaluate(() => window.bricklayer.run({ op: 'selectAll' }));
    assert.ok((await debug(page)).selected > 0);
    await click(page, 'mode.none');
    assert.ok((await debug(page)).selected > 0, 'Orbit mode leaves the selection');
    await click(page, 'mode.select_none');
    assert.equal((await debug(page)).selected, 0, 'Select none clears it');

    // An empty model, one cube, then a floor of 30 x 30: the camera frames the floor.
    await menu(page, 'menu.File', 'file.new');
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 0, y: 0, z: 0 }));
    await nextFrames(page, 3);
    await page.evaluate(() => window.bricklayer.run({ op: 'addCube', x: 1, y: 0, z: 0, nx: 30, nz: 30 }));
    await nextFrames(page, 3);
    const vp = (await debug(page)).viewport;
    for (const corner of [[1, 0, 0], [31, 0, 0], [1, 0, 30], [31, 1, 30]]) {
      const p = await project(page, corner);
      assert.ok(p.x >= vp.x && p.x <= vp.x + vp.w && p.y >= vp.y && p.y <= vp.y + vp.h, `corner ${corner} is in the view (${p.x}, ${p.y})`);
    }
    // A rectangle over a 2 x 2 x 2 block in Body mode: the cubes in sight, or with Through all 8.
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0, nx: 2, ny: 2, nz: 2 });
      bl.run({ op: 'setSelectMode', mode: 'body' });
    });
    await page.keyboard.press('f');
    await nextFrames(page, 3);
    const drag = async () => {
      const corners = [];
      for (const c of [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 2], [2, 2, 0], [2, 0, 2], [0, 2, 2], [2, 2, 2]]) corners.push(await project(page, c));
      const xs = corners.map((p) => p.x), ys = corners.map((p) => p.y);
      await page.mouse.move(Math.min(...xs) - 20, Math.min(...ys) - 20);
      await page.mouse.down();
      await nextFrames(page, 1);
      for (let i = 1; i <= 4; ++i) {
        await page.mouse.move(Math.min(...xs) - 20 + (Math.max(...xs) - Math.min(...xs) + 40) * i / 4, Math.min(...ys) - 20 + (Math.max(...ys) - Math.min(...ys) + 40) * i / 4);
        await nextFrames(page, 1);
      }
      await page.mouse.up();
      await nextFrames(page, 3);
      return debug(page);
    };
    const seen = await drag();
    assert.equal(seen.selected, 7, `the cubes in sight: ${seen.status}`);
    assert.match(seen.status, /Rectangle: 7 cubes .*Through/, 'the status says how many, and of Through');
    await click(page, 'mode.through');
    const all = await drag();
    assert.equal(all.selected, 8, `through the model: ${all.status}`);
    assert.match(all.status, /Rectangle: 8 cubes \(through the model\)/);

    // Post-processing, a move, and the way back by the Post tab's button; Redo returns.
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'enterPostProcessing', level: 1 });
      bl.run({ op: 'setSelectMode', mode: 'vertex' });
      bl.run({ op: 'selectAll' });
      bl.run({ op: 'ppMove', mode: 'relative', x: 5 });
    });
    await click(page, 'tab.post');
    await click(page, 'post.back');
    const back = await stats(page);
    assert.equal(back.phase, 'modelling', 'back to the cubes');
    assert.equal(back.cubes, 8);
    assert.match((await debug(page)).status, /^Back to modelling: .*Redo returns to its 1 edit/);
    await page.keyboard.press('Control+y');
    await page.keyboard.press('Control+y');
    await nextFrames(page, 3);
    const again = await stats(page);
    assert.equal(again.phase, 'post-processing', 'Redo returns to post-processing');
    assert.ok(again.bbox.min[0] > 4, `and to its move (${JSON.stringify(again.bbox)})`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('the selection shows on a face of its own red, and not while a paint tool is on', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await page.evaluate(() => {
      const bl = window.bricklayer;
      bl.run({ op: 'new' });
      bl.run({ op: 'addCube', x: 0, y: 0, z: 0 });
      bl.run({ op: 'setSelectMode', mode: 'face' });
      bl.run({ op: 'select', faces: [[0, 0, 0, 'top']] });
      bl.run({ op: 'setFaces', color: [0.95, 0.1, 0.06, 1] });
    });
    await page.mouse.move(5, 795);
    await nextFrames(page, 4);
    const top = await project(page, [0.5, 1, 0.5]);
    const spot = { x: top.x - 6, y: top.y - 3, w: 12, h: 6 };
    const [r, g, b] = await meanColour(page, spot);
    assert.ok(b > r, `the selected red face shows blue stripes (${[r, g, b].map(Math.round)})`);
    await click(page, 'paint.brush');
    await page.mouse.move(5, 795);
    await nextFrames(page, 4);
    const [r2, g2, b2] = await meanColour(page, spot);
    assert.ok(r2 > 2 * b2 && r2 > 2 * g2, `with the brush on the face shows its own red (${[r2, g2, b2].map(Math.round)})`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
