// Offline and installable: after one visit the editor starts and edits with no network (the
// service worker, shell/sw.js); a new build replaces the kept one whole, and a page never runs a
// mix of two builds, even while a newer worker takes over. The site is a copy of build/web on a
// server of this test's own, which it stops (no network at all) and changes (a rebuild). The
// manifest makes the site installable.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium, launchBrowser, chromiumArgs, root, click, menu, stats, waitForWidget, nextFrames, screenshot, decodePng } from './helpers.mjs';

const built = path.join(root, 'build/web');

// The site's files: those sw-version.js lists, and the worker's two scripts.
function siteFiles(dir) {
  const text = fs.readFileSync(path.join(dir, 'sw-version.js'), 'utf8');
  return JSON.parse(text.slice(text.indexOf('{'), text.lastIndexOf('}') + 1));
}
let site, server, port;
function copySite() {
  site = fs.mkdtempSync(path.join(os.tmpdir(), 'bl-site-'));
  for (const f of [...Object.keys(siteFiles(built).files), 'sw.js', 'sw-version.js']) {
    fs.mkdirSync(path.dirname(path.join(site, f)), { recursive: true });
    fs.copyFileSync(path.join(built, f), path.join(site, f));
  }
}
// A "rebuild": bricklayer.js and bricklayer.wasm say which build they are (a global in the
// script, a custom section at the end of the module: both still run), then the version.
function build(mark, { tornWasm = null } = {}) {
  fs.writeFileSync(path.join(site, 'bricklayer.js'), fs.readFileSync(path.join(built, 'bricklayer.js'), 'utf8') + `\n;window.blBuild = '${mark}';\n`);
  const wasmWith = (m) => {
    const name = Buffer.from('bl-build'), payload = Buffer.from(m);
    return Buffer.concat([fs.readFileSync(path.join(built, 'bricklayer.wasm')), Buffer.from([0, 1 + name.length + payload.length, name.length]), name, payload]);
  };
  fs.writeFileSync(path.join(site, 'bricklayer.wasm'), wasmWith(mark));
  execFileSync('python3', [path.join(root, 'tools/lib/site_version.py'), site]);
  // A server caught in the middle of a rebuild: the list says one wasm, the folder has another.
  if (tornWasm) fs.writeFileSync(path.join(site, 'bricklayer.wasm'), wasmWith(tornWasm));
  return siteFiles(site).version;
}
// holdWasmUntil (a Date.now() time): the server answers bricklayer.wasm no earlier, so that a
// worker's install is still under way then.
const HOLDING_SERVER = `
import sys, time, http.server
sys.path.insert(0, sys.argv[1]); import serve
until = float(sys.argv.pop(2)) / 1000
get = serve.Handler.do_GET
def held(self):
    if self.path.split('?')[0].endswith('/bricklayer.wasm'): time.sleep(max(0, until - time.time()))
    get(self)
serve.Handler.do_GET = held
sys.argv = sys.argv[1:]
serve.main()`;
async function startServer({ holdWasmUntil = 0 } = {}) {
  const args = ['-c', HOLDING_SERVER, path.join(root, 'tools/lib'), String(holdWasmUntil), site, String(port || 0)];
  server = spawn('python3', args, { stdio: ['ignore', 'pipe', 'inherit'] });
  const address = await new Promise((resolve, reject) => {
    let out = '';
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/serving (\S+)/);
      if (m) resolve(m[1]);
    });
    server.on('exit', () => reject(new Error('the site server did not start')));
  });
  port = new URL(address).port;
  return address;
}
async function stopServer() {
  if (!server) return;
  const exited = new Promise((r) => server.once('exit', r));
  server.kill();
  await exited;
  server = null;
}
before(() => copySite());
after(async () => {
  await stopServer();
  fs.rmSync(site, { recursive: true, force: true });
});

// What a page runs: its script's build, and the wasm and script it would be given now (its own
// requests, through the worker like those of its start).
async function builds(page) {
  return page.evaluate(async () => {
    const wasm = new Uint8Array(await (await fetch('bricklayer.wasm')).arrayBuffer());
    const js = await (await fetch('bricklayer.js')).text();
    return { running: window.blBuild, wasm: new TextDecoder().decode(wasm.slice(-2)), js: /blBuild = '(\w+)'/.exec(js)[1] };
  });
}
// The service worker is installed and active (a bounded wait: no worker is a failure, not a hang).
async function workerReady(page) {
  const ready = await page.evaluate(() => Promise.race([
    navigator.serviceWorker.ready.then(() => true),
    new Promise((r) => setTimeout(() => r(false), 20000)),
  ]));
  assert.equal(ready, true, 'a service worker is active');
}
const siteCaches = (page) => page.evaluate(async () => (await caches.keys()).filter((k) => k.startsWith('bricklayer-site-')).sort());
async function waitForCaches(page, want) {
  let have;
  for (let i = 0; i < 250; ++i) {  // the worker may keep a just-closed page's build up to 10 s
    have = await siteCaches(page);
    if (JSON.stringify(have) === JSON.stringify([...want].sort())) return;
    await page.waitForTimeout(100);
  }
  assert.fail(`the kept versions are ${have}, not ${want}`);
}
async function start(page, address) {
  page.on('dialog', (d) => d.accept());  // leaving with unsaved work asks first
  await page.goto(address);
  await page.evaluate(() => window.bricklayerReady);
  await waitForWidget(page, 'menu.File');
}
async function edits(page) {
  await menu(page, 'menu.File', 'file.new');
  await click(page, 'addcube.add');
  assert.equal((await stats(page)).cubes, 1, 'an edit works');
}

test('after one visit the editor starts and edits with no network; a new build replaces the kept one whole', async () => {
  const v1 = build('v1');
  const address = await startServer();
  const browser = await launchBrowser();
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const errors = [];
    context.on('weberror', (e) => errors.push(`pageerror: ${e.error().message}`));
    const a = await context.newPage();
    await start(a, address);
    await workerReady(a);
    await waitForCaches(a, [`bricklayer-site-${v1}`]);

    // No server and no network: the kept version starts, whole, and edits.
    await stopServer();
    await context.setOffline(true);
    await a.reload();
    await a.evaluate(() => window.bricklayerReady);
    await waitForWidget(a, 'menu.File');
    assert.equal(await a.evaluate(() => !!navigator.serviceWorker.controller), true, 'the service worker answered');
    assert.equal((await stats(a)).cubes, 188, 'the spaceship (embedded in the wasm) is open');
    assert.deepEqual(await builds(a), { running: 'v1', wasm: 'v1', js: 'v1' });
    await edits(a);
    await screenshot(a, 'offline-editor');
    const embed = await context.newPage();  // the embedded editor and its ?model= file, offline too
    const embedStart = Date.now();
    await start(embed, `${address}embed.html?model=examples/chair.brl`);
    await embed.waitForFunction(() => window.bricklayer.stats().cubes === 48, null, { timeout: 20000 });
    await embed.close();

    // A rebuild: the next start shows it at once (from the server), while the new worker
    // installs and then keeps it. The embed page, closed within 10 s of its start, leaves the
    // old worker a late look at its caches (prune's timer, up to 21 s after embedStart): the
    // server holds the wasm past that, so the look comes while the new worker installs, and
    // the new version's cache must survive it (CI once lost it so).
    await context.setOffline(false);
    await a.evaluate(() => { window.firstWorker = navigator.serviceWorker.controller; });
    const v2 = build('v2');
    await startServer({ holdWasmUntil: embedStart + 24000 });
    const b = await context.newPage();
    await start(b, address);
    assert.deepEqual(await builds(b), { running: 'v2', wasm: 'v2', js: 'v2' }, 'a reload after a rebuild gets the new build');
    // The new worker takes over (skipWaiting), page a too; a, started from v1, is still open:
    // it keeps its own files, and v1 is kept for it.
    await a.waitForFunction(() => {
      const now = navigator.serviceWorker.controller;
      return now && now !== window.firstWorker && now.state === 'activated';
    }, null, { timeout: 30000 });
    await waitForCaches(b, [`bricklayer-site-${v1}`, `bricklayer-site-${v2}`]);
    assert.deepEqual(await builds(a), { running: 'v1', wasm: 'v1', js: 'v1' }, 'an open page never gets files of another build');
    await a.close();
    await b.reload();
    await b.evaluate(() => window.bricklayerReady);
    await waitForCaches(b, [`bricklayer-site-${v2}`]);  // nobody runs v1: it is gone
    assert.deepEqual(await builds(b), { running: 'v2', wasm: 'v2', js: 'v2' });

    // A server caught mid-rebuild (its list names a wasm it does not have): the new worker does
    // not install, v2 stays whole, and offline it is v2 that starts.
    const v3 = build('v3', { tornWasm: 'v4' });
    const tried = await b.evaluate(async () => {
      const registration = await navigator.serviceWorker.getRegistration();
      await registration.update().catch(() => {});
      const w = registration.installing;
      if (!w) return 'no new worker';
      if (w.state !== 'redundant') await new Promise((r) => w.addEventListener('statechange', () => w.state === 'redundant' && r()));
      return w.state;
    });
    assert.equal(tried, 'redundant', 'the new worker tried to install and gave up');
    await waitForCaches(b, [`bricklayer-site-${v2}`]);
    assert.notEqual(v3, v2);
    await stopServer();
    await context.setOffline(true);
    await b.reload();
    await b.evaluate(() => window.bricklayerReady);
    await waitForWidget(b, 'menu.File');
    assert.deepEqual(await builds(b), { running: 'v2', wasm: 'v2', js: 'v2' }, 'the last whole build');
    await edits(b);
    assert.deepEqual(errors, [], 'no page errors');
  } finally {
    await browser.close();
    await stopServer();
  }
});

test('the site is installable: a manifest with its name, colours and icons', async () => {
  build('v1');
  const address = await startServer();
  // Chromium tells installability in a profile of its own (not in an incognito-like context).
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'bl-profile-'));
  const context = await chromium.launchPersistentContext(profile, { executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs, viewport: { width: 1280, height: 800 } });
  try {
    const page = context.pages()[0] || await context.newPage();
    await start(page, address);
    await workerReady(page);
    const cdp = await context.newCDPSession(page);
    const manifest = await cdp.send('Page.getAppManifest');
    assert.deepEqual(manifest.errors, [], 'the manifest parses');
    const m = JSON.parse(manifest.data);
    assert.equal(m.name, 'Bricklayer');
    assert.equal(m.display, 'standalone');
    const css = fs.readFileSync(path.join(root, 'web/bricklayer.css'), 'utf8');
    assert.ok(css.includes(`background: ${m.background_color}`), `background_color ${m.background_color} is the page's`);
    assert.equal(m.theme_color, m.background_color);
    assert.deepEqual((await cdp.send('Page.getInstallabilityErrors')).installabilityErrors, [], 'Chromium would install it');
    // The icons are PNGs of the sizes they claim, and the SVG draws.
    for (const icon of m.icons) {
      const response = await fetch(new URL(icon.src, address));
      assert.equal(response.headers.get('content-type'), icon.type, icon.src);
      const bytes = Buffer.from(await response.arrayBuffer());
      if (icon.type === 'image/png') {
        const png = decodePng(bytes);
        assert.equal(`${png.width}x${png.height}`, icon.sizes, icon.src);
        assert.equal(png.data[(png.width * (png.height >> 1) + (png.width >> 1)) * 4 + 3], 255, `${icon.src}: the cube is drawn`);
      }
    }
    const svg = await page.evaluate(async () => {
      const img = new Image();
      img.src = 'icons/icon.svg';
      await img.decode();
      return [img.naturalWidth, img.naturalHeight];
    });
    assert.deepEqual(svg, [512, 512]);
    await nextFrames(page, 2);
  } finally {
    await context.close();
    await stopServer();
    fs.rmSync(profile, { recursive: true, force: true });
  }
});
