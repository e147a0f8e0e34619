// Builds a model with the mouse and the keyboard only: AddCube toolbar, face picks in the 3D
// view, Extrude (button and key E), a face's shape (Face form), its colour (Colour tab),
// undo/redo keys. stats() and a BRL export only check the result.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, click, clickWorld, menu, press, typeInto, stats, debug, screenshot, brlText, parseBrl,
  waitForWidget, nextFrames, clickAt,
} from './helpers.mjs';

const TOP = 5;  // face order in BRL: bottom, front, right, back, left, top
const cubeAt = (cubes, x, y, z) => cubes.find((c) => c.cell[0] === x && c.cell[1] === y && c.cell[2] === z);

test('build a model with the mouse and keyboard', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    // File > New
    await menu(page, 'menu.File', 'file.new');
    assert.equal((await stats(page)).cubes, 0, 'File > New empties the model');

    // AddCube toolbar: (0,0,0) and (1,0,0)
    await typeInto(page, 'addcube.x', 0);
    await typeInto(page, 'addcube.y', 0);
    await typeInto(page, 'addcube.z', 0);
    await click(page, 'addcube.add');
    assert.equal((await stats(page)).cubes, 1, 'Add puts one cube');
    await typeInto(page, 'addcube.x', 1);
    await click(page, 'addcube.add');
    let s = await stats(page);
    assert.equal(s.cubes, 2, 'a second cube at x=1');
    assert.deepEqual(s.bbox, { min: [0, 0, 0], max: [2, 1, 1] });

    // Face select mode, frame the model, click the top face of cube (0,0,0), Extrude button.
    await click(page, 'mode.face');
    await menu(page, 'menu.View', 'view.frame');
    await nextFrames(page, 3);
    await clickWorld(page, [0.5, 1, 0.5]);
    await screenshot(page, '02-face-selected');
    await click(page, 'extrude');
    s = await stats(page);
    assert.equal(s.cubes, 3, 'Extrude adds a cube on the selected face');
    assert.ok(cubeAt(parseBrl(await brlText(page)), 0, 1, 0), 'the new cube is on top of (0,0,0)');

    // The top face of the new cube, key E.
    await menu(page, 'menu.View', 'view.frame');
    await clickWorld(page, [0.5, 2, 0.5]);
    await press(page, 'e');
    s = await stats(page);
    assert.equal(s.cubes, 4, 'key E extrudes');
    assert.ok(cubeAt(parseBrl(await brlText(page)), 0, 2, 0), 'the cube of key E is at (0,2,0)');
    await screenshot(page, '03-extruded');

    // Undo / redo with the keys.
    await press(page, 'Control+z');
    assert.equal((await stats(page)).cubes, 3, 'Ctrl+Z undoes the extrusion');
    await press(page, 'Control+Shift+z');
    assert.equal((await stats(page)).cubes, 4, 'Ctrl+Shift+Z redoes it');

    // Select the top face of (0,2,0) and give it the Sphere shape in the Face form.
    await menu(page, 'menu.View', 'view.frame');
    await clickWorld(page, [0.5, 3, 0.5]);
    await click(page, 'tab.faceform');
    await click(page, 'face.top.shape');
    await nextFrames(page, 2);
    await screenshot(page, '04-shape-combo');
    // The list opens under it: Block, Sphere, Octahedron.
    await click(page, 'face.top.shape.sphere');
    let cubes = parseBrl(await brlText(page));
    const top = cubeAt(cubes, 0, 2, 0).faces[TOP];
    assert.notDeepEqual(top.factors, [1, 1, 1], `the top face has the sphere factors now (${top.factors})`);
    assert.deepEqual(cubeAt(cubes, 0, 2, 0).faces[0].factors, [1, 1, 1], 'the other faces keep theirs');
    await screenshot(page, '05-shape');

    // Colour tab: a click in the picker's saturation/value square colours the selected face.
    const before = cubeAt(parseBrl(await brlText(page)), 0, 2, 0).faces[TOP].color;
    await click(page, 'tab.colour');
    const picker = await waitForWidget(page, 'colour.picker');
    const bar = 22;  // hue and alpha bars beside the square
    const sv = Math.min(picker.w - 2 * (bar + 4), picker.h);
    await clickAt(page, picker.x + sv * 0.85, picker.y + sv * 0.15);
    let after = cubeAt(parseBrl(await brlText(page)), 0, 2, 0).faces[TOP].color;
    assert.notDeepEqual(after, before, `the colour changed (${before} -> ${after})`);
    await screenshot(page, '06-colour');
    await press(page, 'Control+z');
    assert.deepEqual(cubeAt(parseBrl(await brlText(page)), 0, 2, 0).faces[TOP].color, before, 'Ctrl+Z restores the colour');
    await press(page, 'Control+y');
    assert.deepEqual(cubeAt(parseBrl(await brlText(page)), 0, 2, 0).faces[TOP].color, after, 'Ctrl+Y redoes the colour');

    // A subdivision level from the slider under the preview (a click near its middle): the
    // sphere-shaped face rounds the top, so the volume drops below the 4 cubes' 4.
    await click(page, 'preview.level', { dx: 0.45 });
    s = await stats(page);
    assert.ok(s.subdivLevel >= 1, `the slider set a subdivision level (${s.subdivLevel})`);
    assert.ok(s.volume < 4 - 1e-3, `the sphere-shaped top face rounds the model (volume ${s.volume})`);

    s = await stats(page);
    assert.equal(s.cubes, 4);
    assert.equal(s.closed, true, 'closed');
    assert.equal(s.manifold, true, 'manifold');
    assert.equal(s.oriented, true, 'oriented');
    assert.equal(s.shells, 1);
    const d = await debug(page);
    assert.equal(d.statusIsError, false, `no error in the status bar (${d.status})`);
    await press(page, 'Escape');  // select none: the colour shows
    await screenshot(page, '07-model-subdivided');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('touch: taps press buttons, one finger orbits, two fingers zoom and pan', async () => {
  const { browser, page, errors } = await openEditor({ hasTouch: true });
  try {
    const tap = async (id) => {
      const r = await waitForWidget(page, id);
      await page.touchscreen.tap(r.x + r.w / 2, r.y + r.h / 2);
      await nextFrames(page, 4);
    };
    await tap('menu.File');
    await tap('file.new');
    assert.equal((await stats(page)).cubes, 0, 'File > New by taps');
    await tap('toolbar.add');  // a finger's toolbar is one row of lists
    await tap('addcube.add');
    assert.equal((await stats(page)).cubes, 1, 'Add by a tap');
    await tap('toolbar.add');
    const before = (await debug(page)).camera.yaw;
    const vp = (await debug(page)).viewport;
    const cdp = await page.context().newCDPSession(page);
    const at = (x, y) => [{ x, y, id: 1 }];
    const x0 = vp.x + vp.w * 0.3, y0 = vp.y + vp.h * 0.5;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(x0, y0) });
    for (let i = 1; i <= 10; ++i) {
      await nextFrames(page, 1);
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(x0 + i * 20, y0) });
    }
    await nextFrames(page, 2);
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await nextFrames(page, 3);
    const after = (await debug(page)).camera.yaw;
    assert.notEqual(after, before, `a one-finger drag orbits (yaw ${before} -> ${after})`);
    assert.equal((await stats(page)).cubes, 1, 'the drag did not edit the model');

    // Two fingers: spreading them zooms in, moving them together pans.
    const two = (ax, bx, y) => [{ x: ax, y, id: 1 }, { x: bx, y, id: 2 }];
    const cx = vp.x + vp.w * 0.5, cy = vp.y + vp.h * 0.5;
    const cam0 = (await debug(page)).camera;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: two(cx - 40, cx + 40, cy) });
    for (let i = 1; i <= 8; ++i) {
      await nextFrames(page, 1);
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: two(cx - 40 - i * 15, cx + 40 + i * 15, cy) });
    }
    await nextFrames(page, 2);
    const cam1 = (await debug(page)).camera;
    assert.ok(cam1.distance < cam0.distance * 0.8, `a pinch apart zooms in (distance ${cam0.distance} -> ${cam1.distance})`);
    for (let i = 1; i <= 8; ++i) {
      await nextFrames(page, 1);
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: two(cx - 160, cx + 160, cy + i * 15).map((p) => ({ ...p, x: p.x + i * 10 })) });
    }
    await nextFrames(page, 2);
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await nextFrames(page, 3);
    const cam2 = (await debug(page)).camera;
    const moved = Math.hypot(...cam2.target.map((v, k) => v - cam1.target[k]));
    assert.ok(moved > 0.05, `a two-finger drag pans (target moved ${moved})`);
    assert.ok(Math.abs(cam2.distance - cam1.distance) < 0.05 * cam1.distance, 'panning keeps the distance');
    assert.equal((await stats(page)).cubes, 1, 'gestures do not edit the model');
    await screenshot(page, '13-touch');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
