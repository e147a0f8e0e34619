// Post-processing updates locally (issue 28): an edit that keeps the topology (move, scale, colour,
// smooth, their undo and redo) rewrites only the GPU vertices it touched, and a selection change
// only the tint of the faces it changed. After every step of a random sequence of edits and
// selections, the GPU's copy of the mesh (read back) must be exactly what uploading it whole would
// give, and picking must find what was moved where it now is.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { clickAt, debug, menu, nextFrames, openEditor, project, screenshot } from './helpers.mjs';

test('local updates of the post-processing mesh equal a whole upload, and picking follows them', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 900, height: 700 } });
  try {
    const run = (cmd) => page.evaluate((c) => window.bricklayer.run(c), cmd);
    const ok = async (cmd) => {
      const r = await run(cmd);
      assert.ok(r.ok, `${JSON.stringify(cmd)}: ${JSON.stringify(r)}`);
      return r;
    };
    await ok({ op: 'new' });
    await ok({ op: 'addCube', x: 0, y: 0, z: 0, nx: 6, ny: 6, nz: 6, preset: 'sphere' });
    await ok({ op: 'setSubdivLevel', level: 2 });
    await ok({ op: 'enterPostProcessing' });
    const { faces, vertices } = await page.evaluate(() => window.bricklayer.stats());
    assert.ok(faces > 3000, `a mesh of ${faces} faces`);
    const check = async (what) => {
      await nextFrames(page, 2);
      const c = await page.evaluate(() => window.bricklayer._checkView());
      assert.ok(c.ok, JSON.stringify(c));
      assert.equal(c.wrong, 0, `after ${what}: ${c.wrong} of ${c.corners} GPU vertices differ from a whole upload`);
    };
    await check('entering post-processing');

    let seed = 777;
    const rnd = (n) => ((seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) >>> 8) % n;
    let local = 0, whole = 0;
    const steps = [
      async () => {
        await ok({ op: 'setSelectMode', mode: 'vertex' });
        await ok({ op: 'select', vertices: [rnd(vertices), rnd(vertices), rnd(vertices)] });
        return ok({ op: 'ppMove', x: (rnd(5) - 2) * 0.2, y: 0.3 });
      },
      async () => {
        await ok({ op: 'setSelectMode', mode: 'face' });
        await ok({ op: 'select', faces: [rnd(faces), rnd(faces)] });
        return ok({ op: 'ppScale', x: 1.5, y: 0.5, z: 2 });
      },
      async () => {
        await ok({ op: 'setSelectMode', mode: 'face' });
        await ok({ op: 'select', faces: [rnd(faces), rnd(faces), rnd(faces)], add: rnd(2) === 1 });
        return ok({ op: 'ppColor', color: [rnd(4) / 3, 0.5, 0.25, rnd(4) === 0 ? 0.5 : 1] });  // translucent now and then
      },
      async () => {
        await ok({ op: 'setSelectMode', mode: 'face' });
        await ok({ op: 'select', faces: [rnd(faces)] });
        return ok({ op: 'ppSmooth', smooth: rnd(2) === 1 });
      },
      async () => {
        await ok({ op: 'setSelectMode', mode: 'edge' });
        return ok({ op: 'selectAll' });  // all of it moves: uploaded whole
      },
      async () => run({ op: 'ppMove', z: 0.1 }),  // whatever is selected (refused when nothing is)
      ...Array(2).fill(async () => {  // undo, but not out of post-processing
        const state = await page.evaluate(() => window.bricklayer.state());
        return state.undoLabel === 'Enter post-processing' ? null : run({ op: 'undo' });
      }),
      async () => run({ op: 'redo' }),
      async () => ok({ op: 'selectNone' }),
    ];
    for (let i = 0; i < 60; ++i) {
      const k = rnd(steps.length);
      await steps[k]();
      await nextFrames(page, 2);
      const t = (await debug(page)).frameTimes.lastEdit;
      if (t.slots < t.slotsTotal) ++local;
      else ++whole;
      await check(`step ${i} (${k})`);
    }
    assert.ok(local > 10, `${local} local updates (${whole} whole)`);

    // One vertex pulled far out: it is drawn there (the GPU check) and picked there.
    await ok({ op: 'setSelectMode', mode: 'vertex' });
    const mesh = await page.evaluate(() => window.bricklayer.stats());
    assert.equal(mesh.faces, faces, 'no topology change so far');
    await ok({ op: 'select', vertices: [0] });
    await nextFrames(page, 2);
    const before = (await debug(page)).gizmo.centre;  // the selected vertex
    await ok({ op: 'ppMove', y: 4 });
    await check('the vertex pulled out');
    const t = (await debug(page)).frameTimes.lastEdit;
    assert.ok(t.slots < 50 && t.slotsTotal === faces, `a one-vertex move rewrote ${t.slots} of ${t.slotsTotal} faces`);
    const tip = [before[0], before[1] + 4, before[2]];
    await ok({ op: 'selectNone' });
    await menu(page, 'menu.View', 'view.frame_all');
    await nextFrames(page, 2);
    const below = [tip[0], tip[1] - 1.2, tip[2]];  // on the spike, nearer its tip than its base
    const s = await project(page, below);
    await clickAt(page, s.x, s.y);
    await nextFrames(page, 3);
    await screenshot(page, 'post-local-spike');
    const picked = (await debug(page)).gizmo;
    assert.ok(picked && picked.centre, 'a click on the spike selected something');
    assert.ok(Math.hypot(picked.centre[0] - tip[0], picked.centre[1] - tip[1], picked.centre[2] - tip[2]) < 1e-4,
      `the click at the spike picked the vertex at ${picked.centre}, not the moved one at ${tip}`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
