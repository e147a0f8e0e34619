// A level change on a big model is built over several frames: the page keeps drawing, a progress
// bar with Cancel shows over the view, the view picks nothing meanwhile, and the result is the
// same surface a synchronous build gives. Cancel (by mouse and by finger) goes back to the level
// that was shown (these builds are slowed down through a test hook, so that Cancel is pressed
// while they run).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, menu, screenshot, stats, debug, nextFrames, click, tap, waitForWidget } from './helpers.mjs';

// Half the cells of a side^3 block (a fixed pattern: edge and corner contacts everywhere) as
// BRL text, the way a file would bring it.
function halfBlockBrl(side) {
  const face = '0.6 0.6 0.7 1 1 0.5 0.333333343 1';
  const lines = ['# BRL File Saved from Bricklayer', 'type 1'];
  let seed = 7;
  for (let z = 0; z < side; ++z)
    for (let y = 0; y < side; ++y)
      for (let x = 0; x < side; ++x) {
        seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0;
        if ((seed >>> 16) & 1) lines.push(`cube ${x} ${y} ${z} ${Array(6).fill(face).join(' ')}`);
      }
  return lines.join('\n') + '\n';
}

// Asks for `level`; returns what each following frame showed until the build was done and
// sent to the GPU (or `maxFrames`).
async function switchLevel(page, level, maxFrames = 400) {
  return page.evaluate(async ({ level, maxFrames }) => {
    const frame = () => new Promise((r) => requestAnimationFrame(r));
    const result = window.bricklayer.run({ op: 'setSubdivLevel', level });
    const frames = [];
    for (let i = 0; i < maxFrames; ++i) {
      await frame();
      const d = window.bricklayer._debug();
      const ids = window.bricklayer._widgetRects().map((w) => w.id);
      frames.push({ building: d.surfaceBuild.building, progress: d.surfaceBuild.progress, uploading: d.surfaceBuild.uploading,
        bar: ids.includes('view.build_progress'), cancel: ids.includes('view.cancel_build') });
      if (!d.surfaceBuild.building && !d.surfaceBuild.uploading) break;
    }
    return { ok: result.ok, frames };
  }, { level, maxFrames });
}

async function openHalfBlock(page, side) {
  const text = halfBlockBrl(side);
  const r = await page.evaluate((t) => window.bricklayer.open(new TextEncoder().encode(t), 'half.brl'), text);
  assert.equal(r.ok, true, JSON.stringify(r));
  await nextFrames(page, 3);
}

test('a big level change is built over frames with a progress bar, and gives the surface a direct build gives', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await menu(page, 'menu.View', 'view.bbox');  // SwiftShader's raster stays out of the way
    await openHalfBlock(page, 26);
    const cubes = (await stats(page)).cubes;
    assert.ok(cubes > 5000, `${cubes} cubes`);
    // A look at the progress window (whatever frame the screenshot catches), then level 0 again.
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 3 }));
    await nextFrames(page, 2);
    await screenshot(page, 'progress-building');
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 0 }));
    await nextFrames(page, 2);
    const run = await switchLevel(page, 3);
    assert.equal(run.ok, true);
    const during = run.frames.filter((f) => f.building);
    console.log(`# level 3 of ${cubes} cubes built over ${run.frames.length} frames`);
    assert.ok(during.length >= 2, `built over ${run.frames.length} frames: ${JSON.stringify(run.frames.slice(0, 5))}`);
    assert.ok(during.slice(1).every((f) => f.bar && f.cancel), 'the progress bar and Cancel show while it builds');
    for (let i = 1; i < during.length; ++i) assert.ok(during[i].progress >= during[i - 1].progress, 'progress only grows');
    assert.equal(run.frames.at(-1).building, false, 'the build ends');
    await nextFrames(page, 2);  // (the last frame's widgets were laid out before its upload ended)
    assert.ok(!(await page.evaluate(() => window.bricklayer._widgetRects().some((w) => w.id === 'view.build_progress'))),
      'and the bar goes');
    const stepped = await stats(page);
    assert.equal(stepped.subdivLevel, 3);
    // The same model and level through stats() alone (which builds at once) in a fresh page.
    const { browser: b2, page: p2 } = await openEditor();
    try {
      await openHalfBlock(p2, 26);
      await p2.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 3 }));
      const direct = await stats(p2);
      for (const k of ['faces', 'vertices', 'edges', 'shells', 'closed', 'manifold', 'oriented'])
        assert.equal(stepped[k], direct[k], k);
      assert.ok(Math.abs(stepped.volume - direct.volume) < 1e-9 * direct.volume, 'volume');
    } finally {
      await b2.close();
    }
    await screenshot(page, 'progress-done');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

// Opening a big model: its shell is built over frames as well, before its surface, under the
// same progress bar (no Cancel: there is no level to go back to), and then sent to the GPU over
// frames; the view picks nothing meanwhile.
test('a big model opened is built over frames, shell first, with a progress bar', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await menu(page, 'menu.View', 'view.bbox');
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 1 }));
    await page.evaluate(() => window.bricklayer._setBuildStepCap(2));
    const text = halfBlockBrl(38);  // about 27,000 cubes: the shell takes several steps
    const run = await page.evaluate(async (t) => {
      const frame = () => new Promise((r) => requestAnimationFrame(r));
      const result = window.bricklayer.open(new TextEncoder().encode(t), 'half.brl');
      const frames = [];
      for (let i = 0; i < 2000; ++i) {
        await frame();
        const d = window.bricklayer._debug();
        const ids = window.bricklayer._widgetRects().map((w) => w.id);
        frames.push({ building: d.surfaceBuild.building, shell: d.surfaceBuild.shell, progress: d.surfaceBuild.progress,
          uploading: d.surfaceBuild.uploading, bar: ids.includes('view.build_progress'), cancel: ids.includes('view.cancel_build') });
        if (!d.surfaceBuild.building && !d.surfaceBuild.uploading) break;
      }
      return { ok: result.ok, frames };
    }, text);
    assert.equal(run.ok, true);
    const shellFrames = run.frames.filter((f) => f.shell);
    console.log(`# opened over ${run.frames.length} frames, the shell over ${shellFrames.length}`);
    assert.ok(shellFrames.length >= 2, `the shell over ${shellFrames.length} frames: ${JSON.stringify(run.frames.slice(0, 4))}`);
    assert.ok(run.frames.filter((f) => f.building && !f.shell).length >= 2, 'then the surface over frames');
    const firstSurface = run.frames.findIndex((f) => !f.shell);
    assert.ok(run.frames.slice(firstSurface).every((f) => !f.shell), 'shell first, then surface');
    assert.ok(shellFrames.slice(1).every((f) => f.bar && !f.cancel), 'the bar shows, without Cancel');
    const during = run.frames.filter((f) => f.building);
    for (let i = 1; i < during.length; ++i) assert.ok(during[i].progress >= during[i - 1].progress, 'progress only grows');
    // Then the surface goes to the GPU over frames, under the bar, and the view picks nothing.
    const uploadFrames = run.frames.filter((f) => f.uploading);
    console.log(`# sent to the GPU over ${uploadFrames.length} frames`);
    assert.ok(uploadFrames.length >= 2, `uploaded over ${uploadFrames.length} frames`);
    assert.ok(uploadFrames.every((f) => !f.building && f.bar && !f.cancel), 'after the build, under the bar');
    assert.equal(run.frames.at(-1).building, false, 'the build ends');
    assert.equal(run.frames.at(-1).uploading, false, 'and the upload');
    await page.evaluate(() => window.bricklayer._setBuildStepCap(0));
    const stepped = await stats(page);
    const { browser: b2, page: p2 } = await openEditor();
    try {
      await p2.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 1 }));
      await openHalfBlock(p2, 38);
      const direct = await stats(p2);
      for (const k of ['cubes', 'faces', 'vertices', 'edges', 'shells', 'closed', 'manifold', 'oriented', 'subdivLevel'])
        assert.equal(stepped[k], direct[k], k);
    } finally {
      await b2.close();
    }
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

for (const { name, viewport, hasTouch } of [
  { name: 'mouse, 1280 x 800', viewport: { width: 1280, height: 800 }, hasTouch: false },
  { name: 'finger, tablet 1024 x 768', viewport: { width: 1024, height: 768 }, hasTouch: true },
  { name: 'finger, phone 390 x 844', viewport: { width: 390, height: 844 }, hasTouch: true },
]) {
  test(`Cancel goes back to the level shown (${name})`, async () => {
    const { browser, page, errors } = await openEditor({ viewport, hasTouch });
    try {
      await menu(page, 'menu.View', 'view.bbox');
      await openHalfBlock(page, 26);
      const before = await stats(page);
      // Builds go slowly here (2 ms of work a frame), so that Cancel can be pressed in time.
      await page.evaluate(() => window.bricklayer._setBuildStepCap(2));
      await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 3 }));
      await waitForWidget(page, 'view.cancel_build');
      await nextFrames(page, 2);
      await screenshot(page, `progress-${viewport.width}`);
      assert.equal((await debug(page)).surfaceBuild.building, true, 'still building');
      if (hasTouch) await tap(page, 'view.cancel_build');
      else await click(page, 'view.cancel_build');
      await screenshot(page, `progress-cancelled-${viewport.width}`);
      const d = await debug(page);
      assert.equal(d.surfaceBuild.building, false, 'no build left');
      const after = await stats(page);
      assert.equal(after.subdivLevel, before.subdivLevel, 'back at the level shown');
      assert.equal(after.faces, before.faces);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

// A big file dropped on the page: "Opening NAME (N MB)…" shows over the page (painted before
// the file is read), then the model opens and the notice goes.
test('a big dropped file says it is opening before it is read, then opens', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 } });
  try {
    const text = halfBlockBrl(38);  // about 27,000 cubes, 6 MB
    const seen = await page.evaluate(async (brl) => {
      const overlay = document.getElementById('overlay'), status = document.getElementById('status');
      const log = [];
      const note = () => log.push({ text: status.textContent, shown: !overlay.classList.contains('hidden') });
      new MutationObserver(note).observe(overlay, { attributes: true, subtree: true, childList: true, characterData: true });
      const file = new File([brl], 'big.brl');
      const dt = new DataTransfer();
      dt.items.add(file);
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      for (let i = 0; i < 300 && window.bricklayer.stats().cubes === 188; ++i) await new Promise((r) => setTimeout(r, 50));
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      return { log, size: file.size, cubes: window.bricklayer.stats().cubes, hidden: overlay.classList.contains('hidden') };
    }, text);
    assert.ok(seen.size > 4 << 20, `a big file (${seen.size} bytes)`);
    assert.ok(seen.log.some((l) => l.shown && /^Opening big\.brl \(\d+ MB\)…$/.test(l.text)), JSON.stringify(seen.log));
    assert.ok(seen.cubes > 10000, `the file opened (${seen.cubes} cubes)`);
    assert.equal(seen.hidden, true, 'the notice went');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
