// The embed protocol across origins, each page from a real local server (Chromium will not frame
// a cross-origin page into one that a test only routes): a host on one port frames the editor
// served on another. An allowed host drives it and hears its events; a host that is not on the
// frame's ?origins= list may not even frame it (the server's frame-ancestors), and where a
// server names no frame-ancestors it changes nothing and hears nothing; ?model= on another site
// without CORS fails with a clear error and leaves the start model.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launchBrowser, url as editorUrl, root, screenshot } from './helpers.mjs';

const editorOrigin = new URL(editorUrl).origin;

// The host site: a page that frames ?editor= and keeps every message it gets in window.got.
let hostDir, hostServer, hostUrl;
before(async () => {
  hostDir = fs.mkdtempSync(path.join(os.tmpdir(), 'bl-host-'));
  fs.writeFileSync(path.join(hostDir, 'host.html'), `<!doctype html><meta charset="utf-8"><link rel="icon" href="data:,">
<body style="margin:0"><iframe id="f" style="width:900px;height:600px;border:0"></iframe>
<script>
  window.got = [];
  window.addEventListener('message', (e) => window.got.push({ origin: e.origin, data: e.data }));
  document.getElementById('f').src = new URLSearchParams(location.search).get('editor');
</script></body>`);
  fs.copyFileSync(path.join(root, 'examples', 'chair.brl'), path.join(hostDir, 'chair.brl'));
  // Another site, served as any plain server would (serve.py's policy is the editor's, not a
  // host's: it would forbid this page's inline script and its frame of another origin).
  hostServer = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', hostDir], { stdio: ['ignore', 'pipe', 'ignore'] });
  hostUrl = await new Promise((resolve, reject) => {
    let out = '';
    hostServer.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/port (\d+)/);
      if (m) resolve(`http://127.0.0.1:${m[1]}/`);
    });
    hostServer.on('exit', () => reject(new Error('the host server did not start')));
  });
  assert.notEqual(new URL(hostUrl).origin, editorOrigin, 'two origins');
});
after(() => {
  hostServer?.kill();
  fs.rmSync(hostDir, { recursive: true, force: true });
});

// Opens the host page framing `embedQuery` (embed.html?...) and waits until the editor in the
// frame is ready (seen from inside the frame, which Playwright may enter whatever its origin).
// withoutFrameAncestors: embed.html as from a server that sends no frame-ancestors (the header
// is taken out on the way), to see the editor's own guard.
async function hostWith(embedQuery, { waitReady = true, withoutFrameAncestors = false } = {}) {
  const browser = await launchBrowser();
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const consoleLines = [];
  page.on('console', (m) => consoleLines.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => consoleLines.push(`pageerror: ${e.message}`));
  if (withoutFrameAncestors) {
    await page.route(`${editorOrigin}/embed.html*`, async (route) => {
      const response = await route.fetch();
      const headers = response.headers();
      headers['content-security-policy'] = headers['content-security-policy'].replace(/;\s*frame-ancestors[^;]*/, '');
      await route.fulfill({ response, headers });
    });
  }
  const embed = new URL(`embed.html${embedQuery}`, editorUrl).href;
  await page.goto(`${hostUrl}host.html?editor=${encodeURIComponent(embed)}`);
  if (!waitReady) return { browser, page, consoleLines };
  try {
    let frame;
    for (let i = 0; i < 200 && !frame; ++i) {
      frame = page.frames().find((f) => f.url().startsWith(editorOrigin));
      if (!frame) await page.waitForTimeout(50);
    }
    assert.ok(frame, `the editor frame is there (${consoleLines.join(' | ')})`);
    await frame.waitForFunction(() => window.bricklayer && window.bricklayer.ready, null, { timeout: 60000 });
    return { browser, page, frame, consoleLines };
  } catch (e) {
    await browser.close();  // or the test run never ends
    throw e;
  }
}

// Console lines matching every pattern have been logged (10 s at most).
async function waitForLines(lines, patterns) {
  for (let i = 0; i < 200 && !patterns.every((p) => lines.some((l) => p.test(l))); ++i) await new Promise((r) => setTimeout(r, 50));
  for (const p of patterns) assert.ok(lines.some((l) => p.test(l)), `logged ${p}: ${lines.join(' | ')}`);
}

const got = (page) => page.evaluate(() => window.got);
async function waitForMessage(page, predicate, ms = 10000) {
  for (let t = 0; t < ms; t += 100) {
    const m = (await got(page)).find(predicate);
    if (m) return m;
    await page.waitForTimeout(100);
  }
  return null;
}

test('embed: an allowed host on another origin drives the editor and hears its events', async () => {
  const { browser, page, frame, consoleLines } = await hostWith(`?origins=${encodeURIComponent(new URL(hostUrl).origin)}`);
  try {
    const ready = await waitForMessage(page, (m) => m.data && m.data.bricklayer === 'ready');
    assert.ok(ready, 'the ready event came');
    assert.equal(ready.origin, editorOrigin);
    const before = await frame.evaluate(() => window.bricklayer.stats().cubes);
    await page.evaluate((target) => document.getElementById('f').contentWindow.postMessage(
      { bricklayer: 7, call: 'run', args: [{ op: 'addCube', x: 30, y: 0, z: 0 }] }, target), editorOrigin);
    const reply = await waitForMessage(page, (m) => m.data && m.data.bricklayer === 7);
    assert.ok(reply, 'the call was answered');
    assert.equal(reply.data.result.ok, true, JSON.stringify(reply.data.result));
    assert.equal(await frame.evaluate(() => window.bricklayer.stats().cubes), before + 1, 'a cube was added');
    const changed = await waitForMessage(page, (m) => m.data && m.data.bricklayer === 'changed');
    assert.ok(changed, 'a changed event followed the edit');
    assert.equal(changed.data.canUndo, true);
    // Selecting in the editor is an event too.
    await frame.evaluate(() => window.bricklayer.run({ op: 'select', cubes: [[30, 0, 0]] }));
    assert.ok(await waitForMessage(page, (m) => m.data && m.data.bricklayer === 'selection'), 'a selection event came');
    await screenshot(page, '15-embed-cross-origin');
    assert.deepEqual(consoleLines.filter((l) => /^(error|pageerror)/.test(l)), [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('embed: a host that is not allowed may not frame the editor (frame-ancestors)', async () => {
  const { browser, page, consoleLines } = await hostWith('', { waitReady: false });  // only the editor's own origin
  try {
    let refused = false;
    for (let i = 0; i < 100 && !refused; ++i) {
      refused = consoleLines.some((l) => /(Refused to frame|Framing) .*frame-ancestors 'self'/.test(l));
      if (!refused) await page.waitForTimeout(100);
    }
    assert.ok(refused, `Chromium refused the frame: ${consoleLines.join(' | ')}`);
    await page.waitForLoadState('load');  // the host's load waits for its frame, refused or not
    const editorFrames = page.frames().filter((f) => f.url().startsWith(editorOrigin));
    for (const f of editorFrames) assert.equal(await f.evaluate(() => typeof window.bricklayer).catch(() => 'none'), 'none', 'no editor runs in it');
    assert.deepEqual(await got(page), [], 'no event (not even ready) reached the host');
  } finally {
    await browser.close();
  }
});

test('embed: where the server names no frame-ancestors, a host that is not allowed changes nothing and hears nothing', async () => {
  const { browser, page, frame, consoleLines } = await hostWith('', { withoutFrameAncestors: true });
  try {
    const before = await frame.evaluate(() => window.bricklayer.stats().cubes);
    await page.evaluate(() => document.getElementById('f').contentWindow.postMessage(
      { bricklayer: 1, call: 'run', args: [{ op: 'addCube', x: 30, y: 0, z: 0 }] }, '*'));
    await page.evaluate(() => document.getElementById('f').contentWindow.postMessage(
      { bricklayer: 2, call: 'load', args: [new Uint8Array([1, 2, 3]), 'x.brl'] }, '*'));
    // Both messages were taken and ignored (the frame says so as it takes each one).
    await waitForLines(consoleLines, [/ignored a 'run' message/, /ignored a 'load' message/]);
    await frame.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
    assert.equal(await frame.evaluate(() => window.bricklayer.stats().cubes), before, 'the model is unchanged');
    assert.deepEqual(await got(page), [], 'no reply and no event (not even ready) reached the host');
    assert.ok(consoleLines.some((l) => /ignored a 'run' message/.test(l)), 'the frame logged what it ignored');
    assert.ok(consoleLines.some((l) => /is not allowed/.test(l)), 'and that its parent is not allowed');
  } finally {
    await browser.close();
  }
});

test('embed: ?model= on another site without CORS fails clearly and keeps the start model', async () => {
  const origin = new URL(hostUrl).origin;
  const { browser, page, frame } = await hostWith(`?origins=${encodeURIComponent(origin)}&model=${encodeURIComponent(`${hostUrl}chair.brl`)}`);
  try {
    const error = await waitForMessage(page, (m) => m.data && m.data.bricklayer === 'error');
    assert.ok(error, 'the host heard an error');
    assert.match(error.data.error, /Could not open .*chair\.brl: .*CORS/);
    const shown = await frame.evaluate(() => window.bricklayer._status());
    assert.match(shown, /Could not open/, 'the status bar says so');
    const cubes = await frame.evaluate(() => window.bricklayer.stats().cubes);
    assert.notEqual(cubes, 48, 'the chair (48 cubes) did not open');
  } finally {
    await browser.close();
  }
});
