// Share links: File > Copy link puts the model into the link itself (#model=, deflate-raw,
// base64url); opening the link opens that model (the same BRL file), before ?model= and instead
// of the start model. A model too big for a link says so and copies nothing; a broken link says
// what is wrong, opens nothing and leaves the editor as it was; a refused clipboard shows the
// link to copy by hand.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, click, menu, stats, debug, brlText, nextFrames, screenshot, hover, waitForWidget, url } from './helpers.mjs';

const status = async (page) => (await debug(page)).status;
async function waitForStatus(page, re, ms = 15000) {
  let s = '';
  for (const start = Date.now(); Date.now() - start < ms;) {
    s = await status(page);
    if (re.test(s)) return s;
    await nextFrames(page, 2);
  }
  assert.fail(`the status bar never matched ${re}; it says "${s}"`);
}
// The status bar shows a hovered widget's tip over the last message: point at nothing first.
async function statusScreenshot(page, name) {
  await page.mouse.move(5, 790);
  await nextFrames(page, 3);
  await screenshot(page, name);
}
const clipboard = (page) => page.evaluate(() => navigator.clipboard.readText());
const clipboardPermissions = ['clipboard-read', 'clipboard-write'];

// A BRL file of n cubes in a row, each face of its own random colour: text that hardly compresses.
function randomColourModel(n) {
  let seed = 12345;
  const rnd = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648).toFixed(6);
  const lines = ['type 1'];
  for (let i = 0; i < n; ++i) {
    const faces = [];
    for (let f = 0; f < 6; ++f) faces.push(`${rnd()} ${rnd()} ${rnd()} 1 1 1 1 0`);
    lines.push(`cube ${i % 40} ${Math.floor(i / 40)} 0 ${faces.join(' ')}`);
  }
  return lines.join('\n') + '\n';
}

// The link of a text, packed as the editor packs a model (for links the editor would not make);
// `padding` more '#' at its end, made in the page.
async function linkOf(page, text, name, padding = 0) {
  return page.evaluate(async ([t, n, pad]) => {
    const stream = new Blob([new TextEncoder().encode(t + '#'.repeat(pad))]).stream().pipeThrough(new CompressionStream('deflate-raw'));
    const bytes = new Uint8Array(await new Response(stream).arrayBuffer());
    let binary = '';
    for (const b of bytes) binary += String.fromCharCode(b);
    const data = btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
    return `#model=${data}${n ? `&name=${n}` : ''}`;
  }, [text, name, padding]);
}

test('File > Copy link puts the model into a link; the link opens the same model', async () => {
  const a = await openEditor({ permissions: clipboardPermissions });
  let b;
  try {
    // A model of its own: the chair, then a sphere-topped cube beside it.
    const chair = await a.page.evaluate(async () => new Uint8Array(await (await fetch('examples/chair.brl')).arrayBuffer()));
    await a.page.evaluate((bytes) => window.bricklayer.open(new Uint8Array(bytes), 'chair.brl'), Array.from(chair));
    await a.page.evaluate(() => {
      window.bricklayer.run({ op: 'addCube', x: 6, y: 0, z: 0 });
      window.bricklayer.run({ op: 'select', faces: [[6, 0, 0, 'top']] });
      window.bricklayer.run({ op: 'setFaces', preset: 'sphere', color: [0.2, 0.5, 0.9, 0.5] });
    });
    const made = await stats(a.page);
    assert.equal(made.cubes, 49);

    await click(a.page, 'menu.File');
    await hover(a.page, 'file.copy_link');
    await nextFrames(a.page, 40);  // the tooltip
    await screenshot(a.page, 'share-file-menu');
    await click(a.page, 'file.copy_link');
    const said = await waitForStatus(a.page, /Link copied/);
    assert.match(said, /^Link copied \(\d+\.\d KB\): it opens this model in Bricklayer\.$/);
    await statusScreenshot(a.page, 'share-link-copied');
    const link = await clipboard(a.page);
    assert.match(link, new RegExp(`^${url.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}#model=[A-Za-z0-9_-]+&name=chair$`), link);
    assert.ok(link.length < 32 * 1024);
    const api = await a.page.evaluate(() => window.bricklayer.shareLink());
    assert.equal(api.ok, true);
    assert.equal(api.url, link, 'shareLink() gives the link that Copy link copied');
    const made_brl = await brlText(a.page);

    // A fresh browser (no autosave, no cache) opens the link.
    b = await openEditor({ address: link.slice(url.length) });
    const opened = await waitForStatus(b.page, /from the link/);
    assert.equal(opened, 'Opened chair from the link: 49 cubes (Ctrl+Z goes back).');
    const got = await stats(b.page);
    assert.equal(got.cubes, made.cubes, 'the cubes of the link');
    assert.equal(got.volume, made.volume);
    assert.equal(await brlText(b.page), made_brl, 'the very same model (colours, shapes, transparency)');
    assert.equal((await b.page.evaluate(() => window.bricklayer.state())).document, 'chair');
    assert.equal(await b.page.evaluate(() => location.hash), '', 'the spent link left the address (a reload restores the work instead)');
    assert.equal(await b.page.evaluate(() => window.bricklayer.unsavedChanges()), false, 'a link is like an opened file');
    await statusScreenshot(b.page, 'share-link-opened');
    assert.deepEqual(a.errors, [], 'no console errors');
    assert.deepEqual(b.errors, [], 'no console errors');
  } finally {
    await a.browser.close();
    if (b) await b.browser.close();
  }
});

test('a pasted link opens in an open editor, a post-processing mesh too; embed.html#model= comes before ?model=', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const sphereLink = await linkOf(page, await page.evaluate(async () => (await fetch('examples/sphere.brl')).text()), 'ball');
    const sphere = await page.evaluate(async () => {
      const r = window.bricklayer.load(new Uint8Array(await (await fetch('examples/sphere.brl')).arrayBuffer()), 's.brl');
      return r.cubes;
    });
    // A link pasted into the address bar of the open editor changes only the fragment.
    await page.evaluate((hash) => { location.hash = hash; }, sphereLink);
    await waitForStatus(page, /Opened ball from the link/);
    assert.equal((await stats(page)).cubes, sphere);
    assert.equal(await page.evaluate(() => location.hash), '');

    // In post-processing the link carries the free mesh (BRL type 2).
    await page.evaluate(() => window.bricklayer.run({ op: 'enterPostProcessing' }));
    const mesh = await stats(page);
    const meshLink = await page.evaluate(() => window.bricklayer.shareLink());
    assert.equal(meshLink.ok, true, JSON.stringify(meshLink));
    await page.evaluate(() => window.bricklayer.run({ op: 'new' }));
    await page.evaluate((link) => { location.hash = new URL(link).hash; }, meshLink.url);
    await waitForStatus(page, new RegExp(`from the link: ${mesh.faces} faces`));
    assert.equal((await stats(page)).phase, 'post-processing');
    assert.equal((await stats(page)).vertices, mesh.vertices);

    // A context of its own (no autosave of the above).
    const embed = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
    const asked = [];
    embed.on('request', (r) => asked.push(new URL(r.url()).pathname));
    embed.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
    const warnings = [];
    embed.on('console', (m) => { if (m.type() === 'warning') warnings.push(m.text()); });
    await embed.goto(new URL(`embed.html?model=examples/chair.brl${sphereLink}`, url).href);
    await embed.evaluate(() => window.bricklayerReady);
    await waitForStatus(embed, /Opened ball from the link/);
    await embed.evaluate(() => window.bricklayer._startOpened);  // ?model= would be fetched now
    await nextFrames(embed, 3);
    assert.ok(warnings.some((w) => /\?model= is not opened: the link carries its own model/.test(w)), warnings.join('\n'));
    assert.equal((await stats(embed)).cubes, sphere, 'the link, not the chair of ?model=');
    assert.ok(!asked.some((p) => p.endsWith('/chair.brl')), `?model= was not even fetched (${asked.join(' ')})`);
    await embed.evaluate(() => window.bricklayer.undo());
    assert.equal((await stats(embed)).cubes, 188, 'under the link is the start model');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('a model too big for a link says so and copies nothing', async () => {
  const { browser, page, errors } = await openEditor({ permissions: clipboardPermissions });
  try {
    const r = await page.evaluate((text) => window.bricklayer.load(new TextEncoder().encode(text), 'confetti.brl'), randomColourModel(1500));
    assert.equal(r.ok, true, JSON.stringify(r));
    await page.evaluate(() => navigator.clipboard.writeText('before'));
    await menu(page, 'menu.File', 'file.copy_link');
    const said = await waitForStatus(page, /too big/);
    assert.match(said, /^This model is too big for a link: it needs \d+ KB, a link holds at most 32 KB\. Save it as \.brl \(Ctrl\+S\) and send the file instead\.$/);
    await statusScreenshot(page, 'share-too-big');
    assert.equal(await clipboard(page), 'before', 'the clipboard is untouched');
    const api = await page.evaluate(() => window.bricklayer.shareLink());
    assert.equal(api.ok, false);
    assert.equal(api.tooBig, true);
    assert.equal(api.limit, 32 * 1024);
    assert.ok(api.size > api.limit, JSON.stringify(api));
    assert.equal((await stats(page)).cubes, 1500, 'the model is as it was');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('a refused clipboard shows the link to copy by hand', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    await page.evaluate(() => {
      navigator.clipboard.writeText = () => Promise.reject(new DOMException('Write permission denied.', 'NotAllowedError'));
    });
    await menu(page, 'menu.File', 'file.copy_link');
    const said = await waitForStatus(page, /did not let/);
    assert.equal(said, 'The browser did not let the page copy the link (Write permission denied.): it is shown above, to copy by hand.');
    const shown = await page.evaluate(() => ({
      visible: !document.getElementById('bl-link').hidden,
      value: document.getElementById('bl-link-url').value,
      selected: document.activeElement && document.activeElement.id,
    }));
    assert.equal(shown.visible, true);
    assert.match(shown.value, /#model=[A-Za-z0-9_-]+&name=spaceship$/);
    assert.equal(shown.selected, 'bl-link-url', 'the link is selected, ready for Ctrl+C');
    const api = await page.evaluate(() => window.bricklayer.copyLink());
    assert.equal(api.ok, false);
    assert.equal(api.url, shown.value, 'copyLink() still gives the link');
    await statusScreenshot(page, 'share-clipboard-refused');
    // A click in the editor puts it away, and the editor goes on.
    await menu(page, 'menu.File', 'file.new');
    assert.equal(await page.evaluate(() => document.getElementById('bl-link').hidden), true);
    await click(page, 'addcube.add');
    assert.equal((await stats(page)).cubes, 1);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

test('a broken link says what is wrong, opens nothing and leaves the editor usable', async () => {
  const { browser, page: first, errors } = await openEditor();
  try {
    const good = await linkOf(first, await first.evaluate(async () => (await fetch('examples/chair.brl')).text()));
    const data = good.slice('#model='.length);
    const cases = [
      ['not base64url', '#model=this%20is%20not%20base64!', /^This link's model is damaged \(it is not base64url text/],
      // Cut at a multiple of 4 characters: still base64url, but half the deflate stream.
      ['cut short', `#model=${data.slice(0, Math.floor(data.length / 8) * 4)}`, /^This link's model is damaged \(its data does not unpack/],
      ['not deflate', '#model=_____________________w', /^This link's model is damaged \(its data does not unpack/],
      ['not a BRL file', await linkOf(first, 'solid cube\nfacet normal 0 0 1\n'), /^This link does not carry a Bricklayer model/],
      ['a BRL file with an error', await linkOf(first, 'type 1\ncube 0 0 zero\n', 'bad'), /^Open bad\.brl: .*line 2/],
      // A small link that would unpack to 65 MB of text.
      ['too big when unpacked', await linkOf(first, 'type 1\n', '', 65 << 20), /^This link's model unpacks to more than 64 MB: it was not opened\.$/],
    ];
    const start = (await stats(first)).cubes;
    for (const [what, hash, message] of cases) {
      // An editor of its own (its storage cleared: no autosave of the case before).
      const { browser: own, page, errors: pageErrors } = await openEditor({ address: hash });
      const said = await waitForStatus(page, message);
      if (what === 'a BRL file with an error') assert.equal((await debug(page)).statusIsError, true, 'the reader\'s error is red');
      assert.ok(said.length < 200, `${what}: a message that fits the status bar: "${said}"`);
      if (what === 'cut short') await statusScreenshot(page, 'share-broken-link');
      assert.equal((await stats(page)).cubes, start, `${what}: the start model is still open`);
      assert.equal(await page.evaluate(() => location.hash), '', `${what}: the broken link left the address`);
      await menu(page, 'menu.File', 'file.new');
      await click(page, 'addcube.add');
      assert.equal((await stats(page)).cubes, 1, `${what}: the editor still edits`);
      assert.deepEqual(pageErrors, [], `${what}: no page errors`);
      await own.close();
    }
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
