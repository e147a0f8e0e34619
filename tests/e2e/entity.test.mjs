// Entity cubes through the UI: Merge from the Edit menu, a build click on the big face adds a cube
// at the unit under the pointer, Split from the context menu, Scale of Cube from the toolbar's
// Entity list, undo. By mouse at 1280 x 800, by finger at 1024 x 768 and 390 x 844.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openEditor, click, tap, menu, press, stats, debug, rects, nextFrames, waitForWidget, clickAt, project, screenshot,
  brlText, parseBrl, hover,
} from './helpers.mjs';

const run = (page, cmd) => page.evaluate((c) => window.bricklayer.run(c), cmd);
const cubes = async (page) => parseBrl(await brlText(page));
const cells = async (page) => (await cubes(page)).map((c) => c.cell.join(',')).sort();

// A 2 x 2 x 2 block of sphere cubes at the origin, all selected in Body mode, the view framed on it.
async function blockSelected(page) {
  await run(page, { op: 'new' });
  await run(page, { op: 'addCube', x: 0, y: 0, z: 0, nx: 2, ny: 2, nz: 2, preset: 'sphere' });
  await run(page, { op: 'setSelectMode', mode: 'body' });
  await run(page, { op: 'selectAll' });
  await press(page, 'f');
}

function assertSound(s, what) {
  assert.ok(s.closed && s.manifold && s.oriented, `${what}: closed, manifold, oriented (${JSON.stringify(s)})`);
}

// A list item by finger: opens `opener` (tapped again if the first tap went unseen) until `item` shows.
async function openByFinger(page, opener, item) {
  for (let attempt = 0; attempt < 3; ++attempt) {
    await tap(page, opener);
    for (let i = 0; i < 10; ++i) {
      if ((await rects(page)).some((w) => w.id === item)) return;
      await nextFrames(page, 1);
    }
  }
  await waitForWidget(page, item);
}

test('entity cubes by mouse: merge from the Edit menu, build on the big face, split from the context menu, undo', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    await blockSelected(page);
    assert.equal((await stats(page)).faces, 24, 'eight unit cubes: 24 faces');
    await click(page, 'menu.Edit');
    await hover(page, 'edit.entity');
    await click(page, 'edit.entity_merge');
    assert.equal((await debug(page)).status, 'Merged 8 cubes into one 2 x 2 x 2 entity cube');
    let s = await stats(page);
    assert.equal(s.entityCubes, 1);
    assert.equal(s.faces, 6, 'one big cube: 6 faces');
    assert.equal(s.cubes, 8);
    assertSound(s, 'merged');
    assert.ok((await cubes(page)).every((c) => c.entity > 0), 'every cell belongs to the entity in the saved file');

    // Shown at level 2 it rounds as one sphere-like cube: 6 * 16 faces.
    await run(page, { op: 'setSubdivLevel', level: 2 });
    await nextFrames(page, 4);
    s = await stats(page);
    assert.equal(s.faces, 96);
    assertSound(s, 'level 2');
    await page.mouse.move(5, 790);
    await nextFrames(page, 3);
    await screenshot(page, 'entity-merged-1280');

    // Build mode: a click on the top, over its (1, 1, 0) quarter, adds the cube at (1, 2, 0).
    await run(page, { op: 'setSubdivLevel', level: 0 });
    await press(page, 'b');
    const top = await project(page, [1.5, 2, 0.5]);
    await clickAt(page, top.x, top.y);
    await press(page, 'b');
    assert.ok((await cells(page)).includes('1,2,0'), `a cube on the unit under the pointer (${await cells(page)})`);
    s = await stats(page);
    assert.equal(s.cubes, 9);
    assertSound(s, 'a cube on the entity');
    assert.ok(s.faces > 6 + 5, `the top is split into rectangles around the new cube (${s.faces} faces)`);

    // Body mode: a click on the entity selects all of it; the context menu splits it.
    const side = await project(page, [2, 1, 1]);
    await clickAt(page, side.x, side.y);
    assert.equal((await debug(page)).status, '8 selected');
    await clickAt(page, side.x, side.y, { button: 'right' });
    await hover(page, 'context.entity');
    await click(page, 'context.entity_split');
    assert.equal((await debug(page)).status, 'Split 1 entity cube into 8 cubes');
    s = await stats(page);
    assert.equal(s.entityCubes, 0);
    assertSound(s, 'split');
    await press(page, 'Control+z');
    assert.equal((await debug(page)).status, 'Undo: Split cube');
    assert.equal((await stats(page)).entityCubes, 1);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

for (const viewport of [{ width: 1024, height: 768 }, { width: 390, height: 844 }]) {
  test(`entity cubes by finger at ${viewport.width} x ${viewport.height}: merge, grow by Scale of Cube, all on the screen`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch: true });
    try {
      await blockSelected(page);
      const phone = viewport.width < 600;
      // The toolbar's Entity list where there is room for it; on an upright phone Edit > Entity cube.
      const opener = phone ? null : 'toolbar.entity';
      const prefix = phone ? 'edit.entity_' : 'entity.';
      const openList = async () => {
        if (!phone) return openByFinger(page, opener, prefix + 'merge');
        await openByFinger(page, 'menu.Edit', 'edit.entity');
        await openByFinger(page, 'edit.entity', prefix + 'merge');
      };
      await openList();
      for (const r of (await rects(page)).filter((w) => w.id.startsWith(prefix)))
        assert.ok(r.x >= 0 && r.y >= 0 && r.x + r.w <= viewport.width + 0.5 && r.y + r.h <= viewport.height + 0.5,
          `${r.id} is on the screen (${JSON.stringify(r)})`);
      await screenshot(page, `entity-list-${viewport.width}`);
      await tap(page, prefix + 'merge');
      assert.equal((await stats(page)).entityCubes, 1);
      await openList();
      await tap(page, prefix + 'grow_x');
      assert.equal((await debug(page)).status, 'Grew the entity cube along x to 3 x 2 x 2');
      const s = await stats(page);
      assert.equal(s.cubes, 12);
      assert.equal(s.faces, 6);
      assertSound(s, 'grown');
      await nextFrames(page, 3);
      await screenshot(page, `entity-grown-${viewport.width}`);
      assert.deepEqual(errors, []);
    } finally {
      await browser.close();
    }
  });
}
