// The editor's layout at three sizes (issue 27): with a mouse at 1280 x 800, by finger at a
// tablet's 1024 x 768 and a phone's 390 x 844. In every state a user reaches (each toolbar list,
// each menu, each tab of the side panel scrolled from top to bottom, the colour popup, the
// Export dialog, post-processing), no control lies over another, nothing is cut off, and by
// finger every control, list rows included, is at least 44 x 44 px (layout-checks.mjs). The
// tablet's toolbar is one row, as the phone's.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, tap, click, nextFrames, rects, debug, screenshot, waitForWidget } from './helpers.mjs';
import { layoutProblems } from './layout-checks.mjs';

const sizes = [
  { viewport: { width: 1280, height: 800 }, finger: false },
  { viewport: { width: 1024, height: 768 }, finger: true },
  { viewport: { width: 390, height: 844 }, finger: true },
];
const run = (page, command) => page.evaluate((c) => window.bricklayer.run(c), command);

for (const { viewport, finger } of sizes) {
  const { width: W, height: H } = viewport;
  const how = finger ? 'by finger' : 'with a mouse';
  test(`layout ${W} x ${H} ${how}: no control covers another, nothing is cut off${finger ? ', every control is 44 px' : ''}`, async () => {
    // Device scale 0.25: the same layout, a sixteenth of the pixels (it reads rectangles only).
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: finger, deviceScaleFactor: 0.25 });
    const problems = new Map();  // problem -> the state that showed it
    const press = (id) => (finger ? tap(page, id) : click(page, id));
    const has = async (id) => (await rects(page)).some((r) => r.id === id);
    const check = async (where) => {
      await nextFrames(page, 2);
      for (const p of layoutProblems(await rects(page), { finger })) if (!problems.has(p)) problems.set(p, where);
    };
    const escape = async () => {
      await page.keyboard.press('Escape');
      await nextFrames(page, 3);
    };
    try {
      // The top face of the highest cube (the model's own BRL text says where its cubes are).
      const top = await page.evaluate(() => new TextDecoder().decode(window.bricklayer.export('brl')).split('\n')
        .filter((l) => l.startsWith('cube ')).map((l) => l.split(/\s+/).slice(1, 4).map(Number))
        .reduce((a, b) => (b[1] > a[1] ? b : a)));
      assert.ok((await run(page, { op: 'select', faces: [[...top, 'top']] })).ok);
      await check('start');
      // By finger, one toolbar row: everything in it lies on the first row below the menu bar.
      const oneRow = async (where, viewChecked = true) => {
        if (!finger) return;
        const all = await rects(page);
        const menuBar = all.find((r) => r.id === 'menu.File');
        const row = all.filter((r) => (/^(toolbar|build)\./.test(r.id) || r.id === 'extrude') && r.y >= menuBar.y + menuBar.h);
        const tops = new Set(row.map((r) => Math.round(r.y)));
        assert.equal(tops.size, 1, `${where}: the toolbar is one row (${row.map((r) => `${r.id}@${Math.round(r.y)}`).join(' ')})`);
        if (viewChecked) assert.ok((await debug(page)).viewport.h > H * 0.75, `${where}: the view has most of the height (${(await debug(page)).viewport.h} of ${H})`);
      };
      await oneRow('modelling');
      // Each toolbar list, or the mouse's own toolbar popups.
      const lists = finger ? ['toolbar.add', 'toolbar.select', 'toolbar.move', 'toolbar.paint', 'toolbar.symmetry', 'toolbar.entity']
        : ['toolbar.symmetry', 'toolbar.entity', 'paint.colour'];
      for (const id of lists) {
        if (!(await has(id))) continue;
        await press(id);
        await check(`${id} open`);
        if (id === 'toolbar.add' || id === 'addcube.batch') {
          await press('addcube.batch');
          await check('Add list with Batch on');
          await press('addcube.batch');
        }
        await escape();
      }
      // The menus.
      for (const id of ['menu.File', 'menu.Edit', 'menu.View', 'menu.Help']) {
        await press(id);
        await check(`${id} open`);
        await escape();
      }
      // The side panel (a phone's bottom sheet), each tab from top to bottom.
      if (await has('layout.panel')) await press('layout.panel');
      const panel = await waitForWidget(page, 'preview.image');
      // (One wheel event a frame: the editor takes them in turn.)
      const toTop = async () => {
        await page.mouse.move(panel.x + panel.w / 2, Math.min(H - 60, panel.y + panel.h + 40));
        for (let i = 0; i < 10; ++i) {
          await page.mouse.wheel(0, -400);
          await nextFrames(page, 1);
        }
        await nextFrames(page, 2);
      };
      const scrollThrough = async (where) => {
        await page.mouse.move(panel.x + panel.w / 2, Math.min(H - 60, panel.y + panel.h + 40));
        let last = '';
        for (let i = 0; i < 12; ++i) {
          await check(`${where}, scrolled ${i} times`);
          const now = JSON.stringify((await rects(page)).map((r) => [r.id, r.y]));
          if (now === last) break;
          last = now;
          await page.mouse.wheel(0, 300);
          await nextFrames(page, 2);
        }
        await toTop();
      };
      const openTab = async (id) => {
        await page.mouse.move(panel.x + panel.w / 2, Math.min(H - 60, panel.y + panel.h + 40));
        for (let i = 0; i < 12 && !(await has(id)); ++i) {
          await page.mouse.wheel(0, 150);
          await nextFrames(page, 2);
        }
        await press(id);
        await toTop();
      };
      for (const tab of ['tab.faceform', 'tab.colour', 'tab.paint']) {
        await openTab(tab);
        await scrollThrough(tab);
      }
      // The next cube's colour: the picker and the palette in a popup on the screen.
      await press('preview.color');
      await waitForWidget(page, 'preview.color.picker');
      await check('the colour popup');
      await screenshot(page, `layout-colour-${W}x${H}`);
      await escape();
      // A list in the face form (the Shape of a face), by the face form tab.
      await openTab('tab.faceform');
      for (let i = 0; i < 12 && !(await has('face.top.shape')); ++i) {
        await page.mouse.wheel(0, 150);
        await nextFrames(page, 2);
      }
      await press('face.top.shape');
      await waitForWidget(page, 'face.top.shape.sphere');
      await check('a Shape list open');
      await escape();
      // The Export dialog and its format list.
      await press('menu.File');
      await press('file.export_dialog');
      await waitForWidget(page, 'export.ok');
      await check('the Export dialog');
      await press('export.format');
      await waitForWidget(page, 'export.format.fbx');
      await check('the Export dialog\'s format list');
      await screenshot(page, `layout-export-${W}x${H}`);
      await escape();
      await escape();
      // Post-processing: its tab from top to bottom.
      assert.ok((await run(page, { op: 'enterPostProcessing', level: 0 })).ok);
      assert.ok((await run(page, { op: 'select', faces: [0] })).ok);
      await nextFrames(page, 3);
      assert.ok((await run(page, { op: 'setSelectMode', mode: 'vertex' })).ok);
      await nextFrames(page, 3);
      await oneRow('post-processing, Vertex mode (the longest name on the Select list\'s button)', false);
      assert.ok((await run(page, { op: 'setSelectMode', mode: 'face' })).ok);
      await nextFrames(page, 3);
      await scrollThrough('post-processing');
      await screenshot(page, `layout-post-${W}x${H}`);
      assert.deepEqual([...problems].map(([p, where]) => `${where}: ${p}`), [], 'controls covered, cut off or too small');
      assert.deepEqual(errors, [], 'no console errors');
    } catch (e) {
      await screenshot(page, `layout-failed-${W}x${H}`);
      throw e;
    } finally {
      await browser.close();
    }
  });
}
