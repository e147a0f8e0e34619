// The pages run under a strict Content-Security-Policy (tools/lib/serve.py sends it with every
// page, docs/web.md says what a server must send): no inline script, style or handler, scripts
// and workers of the site only, the wasm compiled from the site's own bytes. embed.html's
// frame-ancestors lists the parents of its ?origins= (strictly checked). While each page loads,
// edits, exports (a download) and autosaves, nothing violates the policy.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, url, click, menu, stats, nextFrames, waitForWidget, screenshot } from './helpers.mjs';


async function policyOf(address) {
  const response = await fetch(new URL(address, url));
  assert.equal(response.status, 200, address);
  await response.arrayBuffer();
  const csp = response.headers.get('content-security-policy');
  assert.ok(csp, `${address} is sent with a Content-Security-Policy`);
  return Object.fromEntries(csp.split(';').map((d) => d.trim().split(/\s+/)).map(([name, ...values]) => [name, values]));
}

test('every page is sent with the strict policy; embed.html names the parents of its ?origins=', async () => {
  for (const page of ['', 'index.html', 'embed.html', 'web/embed-example.html']) {
    const p = await policyOf(page);
    assert.deepEqual(p['default-src'], ["'self'"], page);
    assert.deepEqual(p['script-src'], ["'self'", "'wasm-unsafe-eval'"], `${page}: no inline or eval'd script`);
    assert.deepEqual(p['style-src'], ["'self'"], `${page}: no inline style`);
    assert.deepEqual(p['object-src'], ["'none'"]);
    assert.deepEqual(p['base-uri'], ["'none'"]);
    assert.ok(p['frame-ancestors'], `${page} says who may frame it`);
    if (page !== 'embed.html') assert.deepEqual(p['frame-ancestors'], ["'self'"], page);
  }
  assert.deepEqual((await policyOf('embed.html'))['frame-ancestors'], ["'self'"], 'no ?origins=: the site itself only');
  const listed = await policyOf(`embed.html?model=examples/chair.brl&origins=${encodeURIComponent([
    'https://a.example', 'http://127.0.0.1:9000', 'HTTPS://B.Example:8443', 'http://[::1]:8080',
    // not origins: dropped
    'https://c.example/', 'https://d.example/page', 'javascript:alert(1)', "https://e.example; script-src 'unsafe-inline'",
    'https://user@f.example', 'ftp://g.example', 'https://h.example:99999', '*', "'none'", 'https://*.example',
  ].join(','))}`);
  assert.deepEqual(listed['frame-ancestors'], ["'self'", 'https://a.example', 'http://127.0.0.1:9000', 'https://b.example:8443', 'http://[::1]:8080']);
  assert.deepEqual(listed['script-src'], ["'self'", "'wasm-unsafe-eval'"], 'nothing smuggled into the policy');
  assert.equal(Object.keys(listed).filter((k) => k === 'script-src').length, 1);
});

// A browser whose pages report every violation of their policy (in every frame) into window.__csp.
async function strictBrowser() {
  const browser = await launchBrowser();
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true, permissions: ['clipboard-read', 'clipboard-write'] });
  await context.addInitScript(() => {
    window.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(`${e.effectiveDirective}: ${e.blockedURI} (${e.sourceFile}:${e.lineNumber})`));
  });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error' || /Content Security Policy/i.test(m.text())) problems.push(`${m.type()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  return { browser, context, page, problems };
}
const violations = (frame) => frame.evaluate(() => window.__csp);
// The policy is in force in a page or frame (an inline script is refused and reported): the watch
// works there. The report is taken out of window.__csp again.
async function assertPolicyInForce(frame) {
  const inline = await frame.evaluate(async () => {
    const s = document.createElement('script');
    s.textContent = 'window.__inlineRan = true';
    document.body.appendChild(s);
    // The report is an event of its own: wait for it (5 s at most), not for a time.
    for (let i = 0; i < 250 && !window.__csp.length; ++i) await new Promise((r) => setTimeout(r, 20));
    return { ran: !!window.__inlineRan, reported: window.__csp.splice(0) };
  });
  assert.equal(inline.ran, false, 'an inline script does not run');
  assert.equal(inline.reported.length, 1, 'and is reported');
}
async function autosaved(frame) {
  for (let i = 0; i < 100; ++i) {
    const a = await frame.evaluate(() => window.bricklayer._metrics.autosave);
    if (a && a.stored) return a;
    await frame.waitForTimeout(100);
  }
  return null;
}

for (const page of ['index.html', 'embed.html']) {
  test(`${page} loads, edits, exports, copies a link and autosaves with no violation`, async () => {
    const { browser, page: tab, problems } = await strictBrowser();
    try {
      await tab.goto(new URL(page, url).href);
      await tab.evaluate(() => window.bricklayerReady);
      await waitForWidget(tab, 'menu.File');
      await assertPolicyInForce(tab);
      problems.length = 0;  // the refusal's console line

      await menu(tab, 'menu.File', 'file.new');
      await click(tab, 'addcube.add');
      assert.equal((await stats(tab)).cubes, 1, 'a cube was added');
      const download = tab.waitForEvent('download');
      await click(tab, 'menu.File');
      await click(tab, 'file.export');
      await click(tab, 'file.export_glb');
      assert.match((await download).suggestedFilename(), /\.glb$/, 'the export is a download (a blob: URL)');
      await menu(tab, 'menu.File', 'file.copy_link');
      await nextFrames(tab, 5);
      assert.match(await tab.evaluate(() => navigator.clipboard.readText()), /#model=/, 'the clipboard has the link');
      const saved = await autosaved(tab);
      assert.ok(saved, 'the autosave worker stored the work (a worker of the site)');
      // The editor's own right-click menu: the page's is held back (no inline handler any more).
      assert.equal(await tab.evaluate(() => document.getElementById('canvas').dispatchEvent(new MouseEvent('contextmenu', { cancelable: true, bubbles: true }))), false);
      assert.equal(await tab.evaluate(() => getComputedStyle(document.getElementById('bl-file-input')).display), 'none', 'the picker input is hidden by the style sheet');
      await nextFrames(tab, 3);
      assert.deepEqual(await violations(tab), [], 'no violation');
      assert.deepEqual(problems, [], 'no console errors');
    } finally {
      await browser.close();
    }
  });
}

test('embed-example.html and its frame: adding, undoing, exporting and autosaving break no rule', async () => {
  const { browser, page, problems } = await strictBrowser();
  try {
    await page.goto(new URL('web/embed-example.html', url).href);
    await page.waitForFunction(() => /ready: \d+ cubes/.test(document.getElementById('log').textContent), null, { timeout: 60000 });
    const frame = page.frames().find((f) => /embed\.html/.test(f.url()));
    await frame.waitForFunction(() => window.bricklayer.stats().cubes === 48, null, { timeout: 20000 });
    await assertPolicyInForce(page);
    await assertPolicyInForce(frame);
    problems.length = 0;
    await page.click('#add');
    await page.waitForFunction(() => /added a cube/.test(document.getElementById('log').textContent));
    await page.click('#glb');
    await page.waitForFunction(() => /exported GLB: \d+ bytes/.test(document.getElementById('log').textContent));
    const magic = await page.evaluate(async () => {
      const b = await (await fetch(document.querySelector('#exported a').href)).arrayBuffer();
      return new TextDecoder().decode(new Uint8Array(b, 0, 4));
    });
    assert.equal(magic, 'glTF', 'the host reads back its blob: URL');
    assert.ok(await autosaved(frame), 'the framed editor autosaved');
    assert.equal(await page.evaluate(() => getComputedStyle(document.body).backgroundColor), 'rgb(244, 244, 242)', 'the style sheet applies');
    await screenshot(page, 'csp-embed-example');
    assert.deepEqual(await violations(page), [], 'no violation in the host page');
    assert.deepEqual(await violations(frame), [], 'no violation in the editor frame');
    assert.deepEqual(problems, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
