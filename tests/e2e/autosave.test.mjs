// Unsaved work survives a reload (IndexedDB autosave), comes back as one undoable step, and a
// save clears it. Closing with unsaved changes asks first (beforeunload).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, click, menu, press, stats, debug, nextFrames, screenshot, waitForWidget } from './helpers.mjs';

// The autosave (every 2 s) has stored the model as it is now.
async function waitAutosaved(page) {
  await page.waitForFunction(() => {
    const a = window.bricklayer._metrics.autosave;
    return a?.stored === true && a.revision === window.bricklayer.state().revision;
  }, null, { timeout: 15000 });
}

async function reload(page) {
  await page.reload();
  await page.evaluate(() => window.bricklayerReady);
  await waitForWidget(page, 'menu.File');
  await nextFrames(page, 5);
}

test('autosave: unsaved work comes back after a reload; saving clears it', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const dialogs = [];
    page.on('dialog', (d) => { dialogs.push(d.type()); d.accept(); });
    const ship = (await stats(page)).cubes;
    await menu(page, 'menu.File', 'file.new');
    await click(page, 'addcube.add');
    assert.equal((await stats(page)).cubes, 1);
    await waitAutosaved(page);
    await reload(page);
    assert.ok(dialogs.includes('beforeunload'), 'leaving with unsaved changes asked first');
    let d;
    for (let i = 0; i < 40; ++i) {
      d = await debug(page);
      if (/Restored/.test(d.status)) break;
      await nextFrames(page, 2);
    }
    assert.match(d.status, /Restored your unsaved work/);
    assert.equal((await stats(page)).cubes, 1, 'the one-cube model is back');
    assert.equal(await page.evaluate(() => window.bricklayer.unsavedChanges()), true, 'and still unsaved');
    await screenshot(page, '14-restored');
    await page.mouse.click(400, 400, { button: 'middle' });
    await press(page, 'Control+z');
    assert.equal((await stats(page)).cubes, ship, 'Ctrl+Z goes back to the start model');

    // Save (Ctrl+S): the autosave is cleared, the next start is the spaceship again.
    const download = page.waitForEvent('download');
    await press(page, 'Control+s');
    await download;
    await nextFrames(page, 3);
    dialogs.length = 0;
    await reload(page);
    assert.deepEqual(dialogs, [], 'nothing unsaved: no question');
    await page.evaluate(() => window.bricklayer._startOpened);  // a restore would have opened by now
    assert.equal((await stats(page)).cubes, ship);
    assert.doesNotMatch((await debug(page)).status, /Restored/);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('autosave: embed.html?model= opens its model after the restored work, never under it', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    page.on('dialog', (d) => d.accept());
    await menu(page, 'menu.File', 'file.new');
    await click(page, 'addcube.add');
    await waitAutosaved(page);
    // The same origin's embed shares the autosave: the restore and the ?model= file both come
    // at start, the file (served at once) before the restore (IndexedDB through a worker).
    const embed = await page.context().newPage();
    await embed.route('**/examples/chair.brl', async (route) => route.fulfill({ body: await (await route.fetch()).body() }));
    await embed.goto(new URL('embed.html?model=examples/chair.brl', page.url()).href);
    await embed.evaluate(() => window.bricklayerReady);
    await embed.waitForFunction(() => /Opened chair/.test(window.bricklayer._debug().status), null, { timeout: 20000 });
    await embed.evaluate(() => window.bricklayer._startOpened);  // a restore that came late would open over the chair now
    assert.equal(await embed.evaluate(() => window.bricklayer.stats().cubes), 48, 'the host\'s model is open');
    assert.equal(await embed.evaluate(() => window.bricklayer.undo().ok), true);
    assert.equal(await embed.evaluate(() => window.bricklayer.stats().cubes), 1, 'Ctrl+Z goes back to the restored work');
    await embed.close();
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
