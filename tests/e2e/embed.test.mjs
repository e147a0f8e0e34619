// shell/embed.html in an <iframe>: ?model= opens a file, the postMessage protocol answers calls.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, url, screenshot } from './helpers.mjs';


test('embed.html in an iframe: ?model= and the postMessage protocol', async () => {
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(e.message));
    // A host page on the same origin: any file of the site, then our own content. (That first
    // navigation to a non-HTML file makes Chromium ask for /favicon.ico; answer it.)
    await page.route('**/favicon.ico', (route) => route.fulfill({ status: 204, body: '' }));
    await page.goto(new URL('web/bricklayer-api.js', url).href);
    await page.setContent(`<!doctype html><link rel="icon" href="data:,"><body style="margin:0">
      <iframe id="f" style="width:900px;height:600px;border:0"></iframe></body>`);
    const result = await page.evaluate(async (base) => {
      const frame = document.getElementById('f');
      let next = 1;
      const pending = new Map();
      let readyResolve;
      const ready = new Promise((r) => { readyResolve = r; });
      window.addEventListener('message', (e) => {
        const m = e.data;
        if (m && m.bricklayer === 'ready') readyResolve(m);
        else if (m && pending.has(m.bricklayer)) { pending.get(m.bricklayer)(m.result); pending.delete(m.bricklayer); }
      });
      const call = (name, ...args) => new Promise((resolve) => {
        const id = next++;
        pending.set(id, resolve);
        frame.contentWindow.postMessage({ bricklayer: id, call: name, args }, '*');
      });
      frame.src = new URL('embed.html?model=examples/chair.brl', base).href;
      const hello = await ready;
      // ?model is fetched after ready: wait for the chair.
      let stats;
      for (let i = 0; i < 100; ++i) {
        stats = await call('stats');
        if (stats.cubes === 48) break;
        await new Promise((r) => setTimeout(r, 100));
      }
      const add = await call('run', { op: 'addCube', x: 20, y: 0, z: 0 });
      const glb = await call('export', 'glb');
      const background = await call('exportInBackground', 'glb');  // a Promise inside, one reply outside
      const bad = await call('fly');
      const undo = await call('undo');
      return { hello: hello.bricklayer, stats, add, glbMagic: new TextDecoder().decode(glb.slice(0, 4)), bad, undo,
        background: background.map((f) => [f.name, new TextDecoder().decode(f.bytes.slice(0, 4)), f.bytes.length === glb.length]), after: (await call('stats')).cubes };
    }, url);
    assert.equal(result.hello, 'ready');
    assert.equal(result.stats.cubes, 48, 'embed.html?model=examples/chair.brl opened the chair');
    assert.equal(result.add.ok, true);
    assert.equal(result.glbMagic, 'glTF', 'export() bytes cross the frame boundary');
    assert.deepEqual(result.background, [['chair.glb', 'glTF', true]], 'exportInBackground() answers once its worker is done');
    assert.equal(result.bad.ok, false);
    assert.equal(result.undo.ok, true);
    assert.equal(result.after, 48);
    await screenshot(page, '12-embed');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
