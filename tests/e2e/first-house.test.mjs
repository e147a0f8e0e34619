// A new user's first session, start to end, as issue 27 tried it: by finger at a tablet's
// 1024 x 768 and a phone's 390 x 844, and with a mouse and keys at 1280 x 800. A small house from
// File > New: a batch floor, walls by Build taps and by Multi-select + Extrude, a roof colour typed
// as hex, Sphere on its top faces, level 2, a brush stroke, a fill, the eyedropper, undo and redo
// (two and three fingers, or Ctrl+Z), GLB and STL through File > Export, a 2 x 2 x 2 block merged
// into one cube through a Through rectangle, then post-processing with the gizmo and back.
// Only taps, drags and keys act; the JS API only reads state. A screenshot after each step
// (tests/e2e/artifacts/house-<size>-<step>.png).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {
  openEditor, tap, tapTool, click, clickAt, nextFrames, stats, debug, rects, project, screenshot, waitForWidget, parseBrl, typeInto, saveDownload,
} from './helpers.mjs';

const sessions = [
  { viewport: { width: 1024, height: 768 }, finger: true },
  { viewport: { width: 390, height: 844 }, finger: true },
  { viewport: { width: 1280, height: 800 }, finger: false },
];
const TOP = 5;  // the faces' order in BRL: bottom front right back left top
const hex = (c) => c.slice(0, 3).map((v) => Math.round(v * 255).toString(16).padStart(2, '0')).join('');

for (const { viewport, finger } of sessions) {
  const { width: W, height: H } = viewport;
  test(`first house ${finger ? 'by finger' : 'with a mouse'} at ${W} x ${H}`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: finger });
    const cdp = finger ? await page.context().newCDPSession(page) : null;
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
    let step = 0;
    const shot = (name) => screenshot(page, `house-${W}x${H}-${String(++step).padStart(2, '0')}-${name}`);
    const shown = async (id) => (await rects(page)).find((r) => r.id === id);
    // The cubes as BRL (at level 0: a BRL of a subdivided level is its mesh).
    const cubes = async () => parseBrl(await page.evaluate(() => new TextDecoder().decode(window.bricklayer.export('brl', { subdiv: 0 }))));
    const face = async (cell, dir = TOP) => (await cubes()).find((c) => c.cell.join() === cell.join()).faces[dir];
    const current = async () => (await debug(page)).paint.color;

    // ---- the user's hands: a finger or a mouse and keys
    const press = (id) => (finger ? tapTool(page, id) : click(page, id));
    const type = async (id, text) => {
      if (!finger) return typeInto(page, id, text);
      await tapTool(page, id);  // the page's own field takes the on-screen keyboard
      await page.keyboard.press('Control+a');
      await page.keyboard.type(String(text));
      await page.keyboard.press('Enter');
      await nextFrames(page, 4);
    };
    const at = async (p) => {
      const s = await project(page, p);
      const vp = (await debug(page)).viewport;
      assert.ok(s.x > vp.x && s.x < vp.x + vp.w && s.y > vp.y && s.y < vp.y + vp.h, `(${p}) is in the view`);
      return s;
    };
    const tapWorld = async (p, { add = false } = {}) => {
      const s = await at(p);
      if (finger) {
        await page.touchscreen.tap(s.x, s.y);
        await nextFrames(page, 4);
      } else {
        await clickAt(page, s.x, s.y, { modifiers: add ? ['Control'] : [] });
      }
    };
    const drag = async (from, to, { hold = false } = {}) => {
      if (finger) {
        await touch('touchStart', [{ ...from, id: 1 }]);
        if (hold) for (let i = 0; i < 40 && !(await shown('context.extrude')); ++i) await nextFrames(page, 2);  // a long press first
        for (let i = 1; i <= 10; ++i) {
          await touch('touchMove', [{ x: from.x + (to.x - from.x) * i / 10, y: from.y + (to.y - from.y) * i / 10, id: 1 }]);
          await nextFrames(page, 1);
        }
        await touch('touchEnd', []);
      } else {
        await page.mouse.move(from.x, from.y);
        await nextFrames(page, 1);
        await page.mouse.down();
        for (let i = 1; i <= 10; ++i) {
          await page.mouse.move(from.x + (to.x - from.x) * i / 10, from.y + (to.y - from.y) * i / 10);
          await nextFrames(page, 1);
        }
        await page.mouse.up();
      }
      await nextFrames(page, 4);
    };
    const fingersTap = async (n) => {
      const vp = (await debug(page)).viewport;
      const x = vp.x + vp.w / 2, y = vp.y + vp.h * 0.9;
      const revision = (await page.evaluate(() => window.bricklayer.state())).revision;
      const changed = async () => (await page.evaluate(() => window.bricklayer.state())).revision !== revision;
      // A tap is shorter than 0.6 s: on a loaded machine two frames can take longer, and such a
      // tap is rightly no tap; it is tapped again then (a quick tap that does nothing is not).
      for (let attempt = 0; attempt < 3; ++attempt) {
        const t0 = Date.now();
        await touch('touchStart', Array.from({ length: n }, (_, i) => ({ x: x + (i - (n - 1) / 2) * 40, y, id: i + 1 })));
        await nextFrames(page, 2);  // all fingers seen down together before they lift
        await touch('touchEnd', []);
        const held = Date.now() - t0;
        // The undo or redo it makes shows as a new revision (a loaded machine may take frames).
        for (let i = 0; i < 20 && !(await changed()); ++i) await nextFrames(page, 1);
        if ((await changed()) || held < 500) return;
      }
    };
    const undo = () => (finger ? fingersTap(2) : page.keyboard.press('Control+z').then(() => nextFrames(page, 3)));
    const redo = () => (finger ? fingersTap(3) : page.keyboard.press('Control+Shift+z').then(() => nextFrames(page, 3)));
    // A list of the toolbar's row (finger): closed again once used.
    const closeList = async (id) => {
      if (finger && (await debug(page)).popupOpen && (await shown(id))) await tap(page, id);
    };
    const paintTool = async (tool) => {  // 'brush' | 'fill' | 'eyedropper', on or off
      if (!finger) return click(page, `paint.${tool}`);
      if (await shown('toolbar.paint')) await tap(page, 'toolbar.paint');
      else {
        await tap(page, 'toolbar.select');
        await tap(page, 'toolbar.paint_list');
      }
      await tap(page, `paint.${tool}_item`);
    };
    // The side panel (a phone's sheet opened first), scrolled until `id` shows whole. The panel
    // is beside the view (a tablet, a desktop) or under it (a phone's sheet).
    const panelPoint = async () => {
      const vp = (await debug(page)).viewport;
      return vp.x + vp.w < W - 50 ? { x: (vp.x + vp.w + W) / 2, y: H - 80 } : { x: W / 2, y: H - 80 };
    };
    const sheetClosed = async () => {
      const vp = (await debug(page)).viewport;
      return (await shown('layout.panel')) && vp.y + vp.h > H - 60 && vp.x + vp.w > W - 50;
    };
    const panelShows = async (id) => {
      // (A first tap may only close a list that was open.)
      for (let i = 0; i < 3 && (await sheetClosed()); ++i) {
        await tap(page, 'layout.panel');
        await nextFrames(page, 3);
      }
      assert.ok(!(await sheetClosed()), 'the panel is open');
      const p = await panelPoint();
      await page.mouse.move(p.x, p.y);
      for (let i = 0; i < 20 && !((await shown(id)) && !(await shown(id)).partly); ++i) {
        await page.mouse.wheel(0, 120);
        await nextFrames(page, 2);
      }
      return waitForWidget(page, id);
    };
    const panelToTop = async () => {
      if (await sheetClosed()) return;
      const p = await panelPoint();
      await page.mouse.move(p.x, p.y);
      for (let i = 0; i < 10; ++i) {
        await page.mouse.wheel(0, -400);
        await nextFrames(page, 1);
      }
    };
    const openTab = async (id) => {  // a tab of the side panel, from its top
      await panelToTop();
      await panelShows(id);
      await press(id);
    };
    const foldPanel = async () => {  // a phone's sheet covers half the view
      if ((await shown('layout.panel')) && !(await sheetClosed())) await tap(page, 'layout.panel');
    };

    try {
      // 1. File > New.
      await press('menu.File');
      await press('file.new');
      assert.equal((await stats(page)).cubes, 0, 'File > New: an empty model');

      // 2. A floor of 4 x 1 x 4 by Batch.
      await press('addcube.batch');
      await type('addcube.nx', 4);
      await type('addcube.ny', 1);
      await type('addcube.nz', 4);
      await press('addcube.add');
      await closeList('toolbar.add');
      assert.equal((await stats(page)).cubes, 16, 'a 4 x 1 x 4 floor');
      for (const corner of [[0, 1, 0], [4, 1, 4], [0, 0, 4], [4, 0, 0]]) await at(corner);  // framed
      await shot('floor');

      // 3. Walls: Build, then taps on the floor's top faces.
      await press('build.toggle');
      for (const x of [0.5, 1.5, 2.5]) await tapWorld([x, 1, 0.5]);
      await press('build.toggle');
      assert.equal((await stats(page)).cubes, 19, 'three cubes built by taps');
      await shot('built');

      // 4. Two faces by Multi-select (Ctrl+click with a mouse), then Extrude.
      await press('mode.face');
      if (finger) await tapTool(page, 'mode.multi');
      await closeList('toolbar.select');
      await tapWorld([0.5, 1, 3.5]);
      await tapWorld([1.5, 1, 3.5], { add: true });
      assert.equal((await debug(page)).selected, 2, 'two faces selected');
      await press('extrude');
      assert.equal((await stats(page)).cubes, 21, 'Extrude put a cube on each');
      if (finger) {
        await tapTool(page, 'mode.multi');
        await closeList('toolbar.select');
      }
      await shot('extruded');

      // 5. The roof colour, typed as hex in the Colour tab, on the selected (new top) faces.
      const roofCells = [[0, 1, 3], [1, 1, 3]];
      await tapWorld([0.5, 2, 3.5]);
      if (finger) await tapTool(page, 'mode.multi');
      await closeList('toolbar.select');
      await tapWorld([1.5, 2, 3.5], { add: true });
      if (finger) {
        await tapTool(page, 'mode.multi');
        await closeList('toolbar.select');
      }
      assert.equal((await debug(page)).selected, 2, 'the two roof faces selected');
      await openTab('tab.colour');
      await panelShows('colour.picker.hex');
      await type('colour.picker.hex', '#B03A2E');
      for (const cell of roofCells) assert.equal(hex((await face(cell)).color), 'b03a2e', `the roof face of (${cell}) is red`);
      await shot('roof-colour');

      // 6. Sphere on the roof's top faces (Face form: the top face's Shape list).
      await openTab('tab.faceform');
      await panelShows('face.top.shape');
      await press('face.top.shape');
      await press('face.top.shape.sphere');
      for (const cell of roofCells) assert.notDeepEqual((await face(cell)).factors, [1, 1, 1], `the roof face of (${cell}) is a sphere`);
      await shot('sphere');

      // 7. Level 2 (the Subdivision slider, at its middle).
      await panelToTop();
      const level = await panelShows('preview.level');
      if (finger) await page.touchscreen.tap(level.x + 2 + (level.w - 4) * 0.5, level.y + level.h / 2);
      else await clickAt(page, level.x + 2 + (level.w - 4) * 0.5, level.y + level.h / 2);
      await page.waitForFunction(() => window.bricklayer.stats().subdivLevel === 2, null, { timeout: 20000 });
      await page.waitForFunction(() => !window.bricklayer._debug().surfaceBuild.building, null, { timeout: 20000 });
      await foldPanel();
      await shot('level-2');

      // 8. A colour typed in the next cube's picker, a brush stroke over the floor's middle row.
      await panelToTop();
      await panelShows('preview.color');
      await press('preview.color');
      await type('preview.color.picker.hex', '#2E86C1');
      await page.keyboard.press('Escape');
      await nextFrames(page, 3);
      assert.equal(hex(await current()), '2e86c1', 'the current colour, typed');
      await foldPanel();
      await paintTool('brush');
      await drag(await at([1.5, 1, 1.5]), await at([3.5, 1, 1.5]));
      await paintTool('brush');
      for (const x of [1, 2, 3]) assert.equal(hex((await face([x, 0, 1])).color), '2e86c1', `the stroke painted (${x}, 0, 1)`);
      await shot('brush');

      // 9. Fill: the grey floor joined to (3, 0, 3) turns blue; 10. the eyedropper takes the roof's red.
      await paintTool('fill');
      await tapWorld([3.5, 1, 3.5]);
      await paintTool('fill');
      assert.equal(hex((await face([3, 0, 3])).color), '2e86c1', 'the fill coloured the floor');
      await paintTool('eyedropper');
      await tapWorld([0.5, 2, 3.5]);
      assert.equal(hex(await current()), 'b03a2e', 'the eyedropper took the roof\'s colour');
      if ((await debug(page)).paint.tool !== 'none') await paintTool('eyedropper');
      await shot('fill-eyedropper');

      // 11. Undo the fill, redo it.
      await undo();
      assert.notEqual(hex((await face([3, 0, 3])).color), '2e86c1', 'undo took the fill back');
      await redo();
      assert.equal(hex((await face([3, 0, 3])).color), '2e86c1', 'redo put it back');

      // 12. GLB and STL through File > Export.
      for (const [format, check] of [['glb', (b) => b.subarray(0, 4).toString() === 'glTF'],
        ['stl', (b) => b.length === 84 + 50 * b.readUInt32LE(80) && b.readUInt32LE(80) > 0]]) {
        await press('menu.File');
        await press('file.export_dialog');
        await press('export.format');
        await press(`export.format.${format}`);
        const download = page.waitForEvent('download');
        await press('export.ok');
        const file = await saveDownload(await download, `house-${W}x${H}.${format}`);
        const bytes = fs.readFileSync(file);
        assert.ok(check(bytes), `a ${format.toUpperCase()} file (${bytes.length} bytes)`);
      }
      await shot('exported');

      // 13. A 2 x 2 x 2 block beside the house, taken whole by a Through rectangle, merged.
      await type('addcube.x', 7);
      await type('addcube.nx', 2);
      await type('addcube.ny', 2);
      await type('addcube.nz', 2);
      await press('addcube.add');
      await closeList('toolbar.add');
      assert.equal((await stats(page)).cubes, 29, 'the block added');
      await press('menu.View');  // beside the house, out of sight: View > Frame all
      await press('view.frame_all');
      await press('mode.body');
      await press('mode.through');
      await closeList('toolbar.select');
      const corners = [];
      for (const x of [7, 9]) for (const y of [0, 2]) for (const z of [0, 2]) corners.push(await at([x, y, z]));
      const from = { x: Math.min(...corners.map((p) => p.x)) - 12, y: Math.min(...corners.map((p) => p.y)) - 12 };
      const to = { x: Math.max(...corners.map((p) => p.x)) + 12, y: Math.max(...corners.map((p) => p.y)) + 12 };
      await drag(from, to, { hold: finger });
      assert.equal((await debug(page)).selected, 8, 'the rectangle took all 8 cubes, the hidden one too');
      assert.match((await debug(page)).status, /8/, 'the status bar says how many');
      if (await shown('toolbar.entity')) {
        await press('toolbar.entity');
        await press('entity.merge');
      } else {  // a phone upright: the toolbar's row has no room for it, Edit has it
        await press('menu.Edit');
        await press('edit.entity');
        await press('edit.entity_merge');
      }
      const merged = (await cubes()).filter((c) => c.cell[0] >= 7);
      assert.ok(merged.length >= 1 && merged.every((c) => c.entity !== 0), `the block is one entity cube (${merged.length} cells)`);
      await shot('merged');

      // 14. Post-processing: enter, select a vertex of the roof, drag the gizmo's y arrow, come back.
      await openTab('tab.post');
      await panelShows('post.enter');
      await press('post.enter');
      await press('post.confirm');
      assert.equal((await stats(page)).phase, 'post-processing');
      await foldPanel();
      await press('mode.vertex');
      await closeList('toolbar.select');
      // The mesh's vertex at the middle of a wall's flat top (read from its OBJ: a face point of
      // the subdivision), in sight from above.
      const top = await page.evaluate(() => new TextDecoder().decode(window.bricklayer.export('obj')).split('\n')
        .filter((l) => l.startsWith('v ')).map((l) => l.split(/\s+/).slice(1, 4).map(Number))
        .reduce((a, b) => (Math.hypot(b[0] - 1.5, b[1] - 2, b[2] - 0.5) < Math.hypot(a[0] - 1.5, a[1] - 2, a[2] - 0.5) ? b : a)));
      await tapWorld(top);
      assert.equal((await debug(page)).selected, 1, 'a vertex selected');
      const g = (await debug(page)).gizmo;
      assert.ok(g.shown, 'the gizmo is on the vertex');
      const y = g.handles.find((h) => h.axis === 'y');
      const before = (await stats(page)).bbox.max[1];
      await drag(await project(page, y.moveWorld), await project(page, [y.moveWorld[0], y.moveWorld[1] + 1, y.moveWorld[2]]));
      assert.ok((await stats(page)).bbox.max[1] > before + 0.3, `the drag raised the vertex (${before} -> ${(await stats(page)).bbox.max[1]})`);
      await shot('post-moved');
      await panelShows('post.back');
      await press('post.back');
      assert.equal((await stats(page)).phase, 'modelling', 'Back to modelling');
      assert.equal((await stats(page)).cubes, 29 - 8 + merged.length, 'with the cubes as they were');
      await shot('back');
      assert.deepEqual(errors, [], 'no console errors');
    } catch (e) {
      await shot('failed');
      throw e;
    } finally {
      await browser.close();
    }
  });
}
