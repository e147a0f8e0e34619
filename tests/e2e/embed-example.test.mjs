// The example host page (web/embed-example.html) works as its buttons say: the chair opens in the
// frame, Add a cube adds one (and the host hears 'changed'), Undo takes it back, Export GLB gives a
// GLB file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, url, screenshot } from './helpers.mjs';


test('the example host page drives the embedded editor', async () => {
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(new URL('web/embed-example.html', url).href);
    const log = () => page.locator('#log').textContent();
    await page.waitForFunction(() => /ready: \d+ cubes/.test(document.getElementById('log').textContent), null, { timeout: 60000 });
    const frame = page.frames().find((f) => /embed\.html/.test(f.url()));
    // ?model= opens after ready: wait for the chair.
    await frame.waitForFunction(() => window.bricklayer.stats().cubes === 48, null, { timeout: 20000 });
    await page.click('#add');
    await page.waitForFunction(() => /added a cube/.test(document.getElementById('log').textContent));
    assert.equal(await frame.evaluate(() => window.bricklayer.stats().cubes), 49);
    await page.waitForFunction(() => /changed: revision \d+ \(undo possible\)/.test(document.getElementById('log').textContent));
    await page.click('#undo');
    await page.waitForFunction(() => /undone/.test(document.getElementById('log').textContent));
    assert.equal(await frame.evaluate(() => window.bricklayer.stats().cubes), 48);
    await page.click('#glb');
    await page.waitForFunction(() => /exported GLB: \d+ bytes/.test(document.getElementById('log').textContent));
    const link = page.locator('#exported a');
    assert.match(await link.textContent(), /model\.glb, [\d,]+ bytes/);
    const magic = await page.evaluate(async () => {
      const b = await (await fetch(document.querySelector('#exported a').href)).arrayBuffer();
      return new TextDecoder().decode(new Uint8Array(b, 0, 4));
    });
    assert.equal(magic, 'glTF');
    assert.match(await log(), /ready: \d+ cubes/);
    await screenshot(page, '16-embed-example');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
