// Shared helpers of the end-to-end tests: Debian's Chromium through playwright-core, the page
// of build/web served by run.sh (BL_E2E_URL), clicks on ImGui widgets by id, screenshots.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import zlib from 'node:zlib';
import { after } from 'node:test';
import assert from 'node:assert/strict';

const require = createRequire(import.meta.url);
export const { chromium } = require('../node_modules/playwright-core');

export const here = path.dirname(fileURLToPath(import.meta.url));
export const root = path.resolve(here, '../..');
export const artifacts = path.join(here, 'artifacts');
fs.mkdirSync(artifacts, { recursive: true });
export const url = process.env.BL_E2E_URL || 'http://127.0.0.1:8080/';

// Exactly the flags of docs/toolchain.md: WebGL2 in software, no background networking.
export const chromiumArgs = [
  '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

// One Chromium for every test file (a test file is one process of node's test runner): run.sh
// starts it (browser-server.mjs) and each file connects to it (BL_E2E_BROWSER); without run.sh
// a file launches its own. A launch costs about 2 CPU-s, a fresh browser's first editor page
// 4 CPU-s instead of 1.3, a context about 10 ms. Each test gets contexts of its own through a
// handle whose close() closes only them; the connection closes when the file is done. A test
// that needs other command-line flags gets a browser of its own (extraArgs), and so does every
// handle outside the test runner (the benchmarks: they measure fresh browsers).
const underTestRunner = Boolean(process.env.NODE_TEST_CONTEXT);
let sharedBrowser = null;
if (underTestRunner) after(async () => { if (sharedBrowser) await (await sharedBrowser).close(); });
function ownBrowser(extraArgs) { return !underTestRunner || extraArgs.length > 0; }
function realBrowser(extraArgs = []) {
  const launch = () => chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: [...chromiumArgs, ...extraArgs] });
  if (ownBrowser(extraArgs)) return launch();
  if (!sharedBrowser) sharedBrowser = process.env.BL_E2E_BROWSER ? chromium.connect(process.env.BL_E2E_BROWSER) : launch();
  return sharedBrowser;
}

// SwiftShader rasterises on the CPU, and 4x multisampling is most of a frame's cost there (13
// frames a second at 1280 x 900 with it, 25 without, 42 with half as many device pixels too; 2
// cores). `antialias: false` asks for a context without it, as a device without multisampling
// gets (the app's own fallback, app.cpp): every widget, pick and pixel colour is the same, only
// polygon edges are not smoothed. Tests that look at edges or show the editor keep it on.
async function withoutMultisampling(context) {
  await context.addInitScript(() => {
    const getContext = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (type, attributes) {
      return getContext.call(this, type, type === 'webgl2' ? { ...(attributes || {}), antialias: false } : attributes);
    };
  });
}

// Editors kept for the next test of the same file: a new context and page cost about 4 CPU-s
// to open the editor in (a renderer process, the wasm compiled, a GL context, the service
// worker), the same page about 1.3 CPU-s to open it again. A page goes back to the pool when its
// test closes the browser handle: its listeners, routes and other pages gone, its origins'
// storage cleared (autosave, settings, service worker, caches), at about:blank; the next test's
// openEditor navigates it to its address afresh. Pages differ in what their context was made
// with (touch, device scale, permissions, multisampling): each such kind has its own pool.
const pool = new Map();  // kind -> [{context, page, origins}]
const poolKind = (o) => JSON.stringify([o.hasTouch, o.deviceScaleFactor, [...o.permissions].sort(), o.antialias]);

async function releaseToPool(kind, slot) {
  const { context, page } = slot;
  try {
    if (page.isClosed()) throw new Error('closed');
    page.removeAllListeners();
    await page.unrouteAll({ behavior: 'ignoreErrors' });
    for (const other of context.pages()) if (other !== page) await other.close();
    await page.goto('about:blank');
    const cdp = await context.newCDPSession(page);
    for (const origin of slot.origins) await cdp.send('Storage.clearDataForOrigin', { origin, storageTypes: 'all' });
    await cdp.detach();
    await context.clearCookies();
    slot.origins.clear();
    if (!pool.has(kind)) pool.set(kind, []);
    pool.get(kind).push(slot);
  } catch {
    await context.close().catch(() => {});
  }
}

// A browser for a test: newContext and newPage as Playwright's, close() closes what it opened
// (and gives an editor page of openEditor back to the pool).
// `antialias`: the default of the contexts it makes (see withoutMultisampling).
export async function launchBrowser({ extraArgs = [], antialias = false } = {}) {
  const browser = await realBrowser(extraArgs);
  const contexts = [];
  const pooled = [];  // [kind, slot]
  const handle = {
    async newContext(options = {}) {
      const context = await browser.newContext(options);
      contexts.push(context);
      if (!antialias) await withoutMultisampling(context);
      return context;
    },
    async newPage(options = {}) { return (await handle.newContext(options)).newPage(); },
    // openEditor's page: from the pool, or new (and kept when the test is done).
    async editorPage(kind, options) {
      let slot = ownBrowser(extraArgs) ? null : (pool.get(kind) || []).pop();
      if (slot) {
        await slot.page.setViewportSize(options.viewport);
      } else {
        const context = await browser.newContext(options);
        if (!antialias) await withoutMultisampling(context);
        slot = { context, page: await context.newPage(), origins: new Set() };
      }
      slot.page.on('framenavigated', (f) => { const o = new URL(f.url()).origin; if (o.startsWith('http')) slot.origins.add(o); });
      if (ownBrowser(extraArgs)) contexts.push(slot.context); else pooled.push([kind, slot]);
      return slot;
    },
    async close() {
      await Promise.all(contexts.map((c) => c.close().catch(() => {})));
      for (const [kind, slot] of pooled.splice(0)) await releaseToPool(kind, slot);
      if (ownBrowser(extraArgs)) await browser.close();
    },
  };
  return handle;
}

// SwiftShader's performance notes (e.g. "GPU stall due to ReadPixels" after a screenshot) are
// driver chatter, logged as warnings; everything at level "error" counts as a failure.
// `address`: the page with its query or fragment, relative to the site (default: index.html).
// `antialias`: 4x multisampling as a user's browser has it (off by default: see withoutMultisampling).
// `fresh`: a new context and page, never one a test had before (the start-up measurement).
// `deviceScaleFactor`: by default 0.5 (a browser zoomed out to 50 %: the same layout in CSS
// pixels, a quarter of the device pixels to draw, about a third less of SwiftShader's frame at
// 1280 x 800; the touch layouts too, 10 % less CPU for their files). A test that reads pixels
// off the screen, or whose screenshots are looked at closely, asks for 1.
// `settle`: the editor draws on for 150 ms after each input or change, as for a user; by default
// (false) a test's editor draws only the four frames after it that ImGui needs (each frame is
// work for a software GPU), bricklayer._setSettle(0).
export async function openEditor({ viewport = { width: 1280, height: 800 }, deviceScaleFactor, extraArgs = [], waitReady = true, hasTouch = false, address = '', permissions = [], antialias = false, fresh = false, settle = false } = {}) {
  if (deviceScaleFactor === undefined) deviceScaleFactor = 0.5;
  const browser = await launchBrowser({ extraArgs, antialias });
  const options = { viewport, deviceScaleFactor, hasTouch, acceptDownloads: true, permissions };
  const { context, page } = fresh ? await (async () => { const c = await browser.newContext(options); return { context: c, page: await c.newPage() }; })()
    : await browser.editorPage(poolKind({ hasTouch, deviceScaleFactor, permissions, antialias }), options);
  const errors = [];
  const logs = [];
  page.on('console', (m) => {
    logs.push(`${m.type()}: ${m.text()}`);
    if (m.type() === 'error') errors.push(m.text());
    // A WebGL error is a warning on the console, and a draw call it hits draws nothing.
    else if (/WebGL: INVALID|GL_INVALID/.test(m.text())) errors.push(`WebGL: ${m.text()}`);
  });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(new URL(address, url).href);
  if (waitReady) {
    await page.evaluate(() => window.bricklayerReady);
    if (!settle) await page.evaluate(() => window.bricklayer._setSettle(0));
    await waitForWidget(page, 'menu.File');
  }
  return { browser, context, page, errors, logs };
}

export async function rects(page) {
  return page.evaluate(() => window.bricklayer._widgetRects());
}

export async function waitForWidget(page, id, timeoutMs = 10000) {
  const start = Date.now();
  for (;;) {
    const r = (await rects(page)).find((w) => w.id === id);
    if (r && r.w > 0 && r.h > 0) return r;
    if (Date.now() - start > timeoutMs) {
      const ids = (await rects(page)).map((w) => w.id).join(' ');
      throw new Error(`widget '${id}' did not appear; visible: ${ids}`);
    }
    await nextFrames(page, 1);
  }
}

// Waits until the app has drawn n more frames.
export async function nextFrames(page, n = 2) {
  await page.evaluate((count) => new Promise((resolve) => {
    let left = count;
    const tick = () => (--left <= 0 ? resolve() : requestAnimationFrame(tick));
    requestAnimationFrame(tick);
  }), n);
}

// Waits until the editor idles: its main loop sleeps (no tick until input or a call wakes it).
export async function waitAsleep(page, timeout = 30000) {
  await page.waitForFunction(() => window.bricklayer._debug().asleep, null, { polling: 'raf', timeout });
  return debug(page);
}

// Waits until the app has drawn a frame after `frame` (a _debug().frame).
export async function waitFrameAfter(page, frame, timeout = 30000) {
  await page.waitForFunction((f) => window.bricklayer._debug().frame > f, frame, { polling: 'raf', timeout });
  return debug(page);
}

export async function hover(page, id) {
  const r = await waitForWidget(page, id);
  await page.mouse.move(r.x + r.w / 2, r.y + r.h / 2);
  await nextFrames(page, 2);
  return r;
}

// A real mouse click in the middle of widget `id`: ImGui needs the press and the release on
// separate frames to see a click; what the click did shows in the frame of the release, a popup
// it opens in the frame after. (Each frame a test waits for costs 20-50 ms of a software GPU,
// and a suite of tests waits for tens of thousands: wait for what is needed.)
export async function click(page, id, { dx = 0.5, dy = 0.5 } = {}) {
  const r = await waitForWidget(page, id);
  const x = r.x + r.w * dx, y = r.y + r.h * dy;
  await page.mouse.move(x, y);
  await nextFrames(page, 1);
  await page.mouse.down();
  await nextFrames(page, 1);
  await page.mouse.up();
  await nextFrames(page, 2);
  return r;
}

export async function clickAt(page, x, y, { button = 'left', modifiers = [] } = {}) {
  await page.mouse.move(x, y);
  await nextFrames(page, 1);
  for (const m of modifiers) await page.keyboard.down(m);
  await page.mouse.down({ button });
  await nextFrames(page, 1);
  await page.mouse.up({ button });
  await nextFrames(page, 1);
  for (const m of modifiers) await page.keyboard.up(m);
  await nextFrames(page, 1);
}

// Opens a menu of the menu bar and clicks one of its items.
export async function menu(page, menuId, itemId) {
  await click(page, menuId);
  await click(page, itemId);
}

export async function press(page, keys) {
  await page.keyboard.press(keys);
  await nextFrames(page, 2);
}

// Types a number into an ImGui InputInt/InputFloat field: click, select all, type, Enter.
export async function typeInto(page, id, text) {
  await click(page, id);
  await page.keyboard.press('Control+A');
  await nextFrames(page, 1);
  await page.keyboard.type(String(text), { delay: 20 });
  await nextFrames(page, 1);
  await page.keyboard.press('Enter');
  await nextFrames(page, 3);
}

export const stats = (page) => page.evaluate(() => window.bricklayer.stats());
export const debug = (page) => page.evaluate(() => window.bricklayer._debug());

// Screen position (CSS pixels) of a world point, from the app's camera matrices and view rect.
export async function project(page, p) {
  const d = await debug(page);
  const V = d.camera.view, P = d.camera.projection;  // column-major
  const mul = (M, v) => [0, 1, 2, 3].map((r) => M[r] * v[0] + M[4 + r] * v[1] + M[8 + r] * v[2] + M[12 + r] * v[3]);
  const c = mul(P, mul(V, [p[0], p[1], p[2], 1]));
  const ndc = [c[0] / c[3], c[1] / c[3]];
  const vp = d.viewport;
  return { x: vp.x + (ndc[0] + 1) / 2 * vp.w, y: vp.y + (1 - ndc[1]) / 2 * vp.h };
}

export async function clickWorld(page, p, options) {
  const s = await project(page, p);
  await clickAt(page, s.x, s.y, options);
  return s;
}

export async function screenshot(page, name) {
  const file = path.join(artifacts, name.endsWith('.png') ? name : `${name}.png`);
  await page.screenshot({ path: file });
  return file;
}

// The document as BRL text (a read-only query used to check face attributes).
export async function brlText(page) {
  return page.evaluate(() => new TextDecoder().decode(window.bricklayer.export('brl')));
}

// cube lines of a BRL type 1 (or 1.1) file -> [{cell:[x,y,z], faces:[{color:[r,g,b,a], factors:[f,e,v], smooth}], entity}]
// (entity: the entity cube's id, 0 for a unit cube)
export function parseBrl(text) {
  const cubes = [];
  for (const line of text.split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] !== 'cube') continue;
    const n = t.slice(1).map(Number);
    const faces = [];
    for (let i = 0; i < 6; ++i) {
      const f = n.slice(3 + i * 8, 3 + (i + 1) * 8);
      faces.push({ color: f.slice(0, 4), factors: f.slice(4, 7), smooth: f[7] });
    }
    cubes.push({ cell: n.slice(0, 3), faces, entity: t[52] === 'entity' ? Number(t[53]) : 0 });
  }
  return cubes;
}

export async function saveDownload(download, name) {
  const file = path.join(artifacts, name || download.suggestedFilename());
  await download.saveAs(file);
  return file;
}

// File > Export > itemId: the `count` downloads it starts (OBJ gives two files; 0: not waited for).
export async function exportThroughMenu(page, itemId, count = 1) {
  const downloads = [];
  const seen = new Promise((resolve) => {
    page.on('download', function onDownload(d) {
      downloads.push(d);
      if (downloads.length === count) { page.off('download', onDownload); resolve(); }
    });
  });
  await click(page, 'menu.File');
  // The Export submenu opens on hover. (Its rect is only recorded while it is open, so it is
  // found one row below "Import OBJ..." when it is not in the table yet.)
  const all = await rects(page);
  const exportItem = all.find((r) => r.id === 'file.export');
  if (exportItem) {
    await hover(page, 'file.export');
  } else {
    const above = await waitForWidget(page, 'file.import_obj');
    await page.mouse.move(above.x + above.w / 2, above.y + above.h * 1.5);
    await nextFrames(page, 3);
  }
  await click(page, itemId);
  if (count === 0) return downloads;  // a caller that waits in its own way
  await Promise.race([seen, new Promise((_, reject) => setTimeout(() => reject(new Error(`no download from ${itemId}`)), 15000))]);
  return downloads;
}

// ---- pixels: a PNG screenshot decoded with node's zlib (8-bit RGB/RGBA, no interlace, as
// Chromium writes them), to check colours the user sees.
export function decodePng(buf) {
  let pos = 8, width = 0, height = 0, colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('latin1', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); colorType = body[9];
      if (body[8] !== 8 || body[12] !== 0 || (colorType !== 2 && colorType !== 6)) throw new Error('unsupported PNG');
    } else if (type === 'IDAT') idat.push(body);
    pos += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : 3, stride = width * bpp;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; ++i) {
      const a = i >= bpp ? line[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let p = 0;
      if (filter === 1) p = a; else if (filter === 2) p = b; else if (filter === 3) p = (a + b) >> 1;
      else if (filter === 4) { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c); p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      line[i] = (line[i] + p) & 255;
    }
    for (let x = 0; x < width; ++x) {
      for (let k = 0; k < 3; ++k) out[(y * width + x) * 4 + k] = line[x * bpp + k];
      out[(y * width + x) * 4 + 3] = bpp === 4 ? line[x * bpp + 3] : 255;
    }
    prev = line;
  }
  return { width, height, data: out };
}

// The mean colour [r, g, b] (0-255) of a rectangle of the page as drawn.
export async function meanColour(page, r) {
  const png = await page.screenshot({ clip: { x: r.x, y: r.y, width: Math.max(1, r.w), height: Math.max(1, r.h) } });
  const { width, height, data } = decodePng(png);
  const sum = [0, 0, 0];
  for (let i = 0; i < width * height; ++i) for (let k = 0; k < 3; ++k) sum[k] += data[i * 4 + k];
  return sum.map((v) => v / (width * height));
}

// Until the view has the model whole (built and uploaded), nothing hovered, a few frames later.
export async function drawn(page) {
  await page.waitForFunction(() => {
    const b = window.bricklayer._debug().surfaceBuild;
    return !b.building && !b.uploading;
  }, null, { timeout: 60000 });
  await page.mouse.move(5, 795);  // nothing hovered
  await nextFrames(page, 4);
}

// The mean colour of 7 x 7 pixels around where the world point is drawn.
export async function colourAt(page, p) {
  const s = await project(page, p);
  return meanColour(page, { x: Math.round(s.x) - 3, y: Math.round(s.y) - 3, w: 7, h: 7 });
}
export const show = (c) => c.map(Math.round).join(', ');
export function assertHue(c, hue, what) {
  const [r, g, b] = c, other = { red: Math.max(g, b), green: Math.max(r, b), blue: Math.max(r, g) }[hue];
  const mine = { red: r, green: g, blue: b }[hue];
  assert.ok(mine > 60 && mine > 1.8 * other, `${what} is ${hue} (${show(c)})`);
}

// A tap on a widget (touch emulation: the context needs hasTouch).
export async function tap(page, id) {
  // Where the control is drawn: a menu or popup that has just opened is laid out over its first
  // frames, and a finger taps what it sees (a tap at a rectangle of a frame before landed outside
  // the View menu once, on a loaded machine, and closed it).
  let r = await waitForWidget(page, id);
  for (let i = 0; i < 10; ++i) {
    await nextFrames(page, 1);
    const now = await waitForWidget(page, id);
    const same = now.x === r.x && now.y === r.y && now.w === r.w && now.h === r.h;
    r = now;
    if (same) break;
  }
  await page.touchscreen.tap(r.x + r.w / 2, r.y + r.h / 2);
  await nextFrames(page, 3);
  return r;
}

// A toolbar control by finger. On a phone's one-row toolbar the Add (addcube.*), Select (mode.*)
// and Move (move.*) controls sit in lists under their buttons: the list is opened first.
export async function tapTool(page, id) {
  const opener = id.startsWith('addcube.') ? 'toolbar.add' : id.startsWith('mode.') ? 'toolbar.select'
    : id.startsWith('move.') ? 'toolbar.move' : null;
  const shown = await rects(page);
  if (opener && !shown.some((r) => r.id === id) && shown.some((r) => r.id === opener)) await tap(page, opener);
  return tap(page, id);
}

// File > Open through the page's file picker with the given bytes; waits until the status bar
// names the file (it is read asynchronously, then opened on a later frame) and gives _debug().
export async function openThroughPicker(page, name, buffer) {
  const chooser = page.waitForEvent('filechooser', { timeout: 10000 });
  await click(page, 'menu.File');
  await click(page, 'file.open');
  const fc = await chooser;
  await fc.setFiles({ name, mimeType: 'application/octet-stream', buffer });
  for (let i = 0; i < 50; ++i) {
    await nextFrames(page, 2);
    const d = await debug(page);
    if (d.status && d.status.includes(name)) return d;
  }
  return debug(page);
}
