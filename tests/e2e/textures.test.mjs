// Tiles of the texture atlas on the screen (issue 29): a face shows its tile's pixels where they
// belong (quadrants of four colours, turned and mirrored as asked), sharp at levels 0 and 2 and on
// level 2; a pixel stroke shows at once; undoing the texture shows the plain colour again; an
// emissive face glows in the shade, a metal one shows its colour.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import zlib from 'node:zlib';
import { openEditor, menu, drawn, colourAt, show, assertHue, screenshot } from './helpers.mjs';

const run = (page, cmd) => page.evaluate((c) => window.bricklayer.run(c), cmd);

// A PNG of two 16-pixel tiles: [0, 0] in quadrants red (top left), blue (top right), green
// (bottom left), yellow (bottom right); [1, 0] white.
function atlasPng() {
  const w = 32, h = 16, rows = [];
  for (let y = 0; y < h; ++y) {
    const row = [0];
    for (let x = 0; x < w; ++x) {
      let c = [255, 255, 255];
      if (x < 16) c = y < 8 ? (x < 8 ? [255, 0, 0] : [0, 0, 255]) : (x < 8 ? [0, 255, 0] : [255, 255, 0]);
      row.push(...c, 255);
    }
    rows.push(Buffer.from(row));
  }
  const chunk = (type, data) => {
    const len = Buffer.alloc(4);
    len.writeUInt32BE(data.length);
    const body = Buffer.concat([Buffer.from(type), data]);
    const crc = Buffer.alloc(4);
    crc.writeUInt32BE(zlib.crc32 ? zlib.crc32(body) : crc32(body));
    return Buffer.concat([len, body, crc]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(w, 0);
  ihdr.writeUInt32BE(h, 4);
  ihdr.set([8, 6, 0, 0, 0], 8);
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr),
    chunk('IDAT', zlib.deflateSync(Buffer.concat(rows))), chunk('IEND', Buffer.alloc(0))]);
}
function crc32(buf) {
  let c, crc = 0xffffffff;
  for (const b of buf) {
    c = (crc ^ b) & 0xff;
    for (let k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    crc = (crc >>> 8) ^ c;
  }
  return (crc ^ 0xffffffff) >>> 0;
}
const isYellow = (c) => c[0] > 60 && c[1] > 60 && c[2] < 0.5 * Math.min(c[0], c[1]);

// The front face (z = 1) of the cube at the origin, at (s, t) of it (s = x, t = y).
const front = (s, t) => [s, t, 1];

async function quadrants(page, where, expect) {
  const at = { tl: front(0.25, 0.75), tr: front(0.75, 0.75), bl: front(0.25, 0.25), br: front(0.75, 0.25) };
  for (const [q, hue] of Object.entries(expect)) {
    const c = await colourAt(page, at[q]);
    if (hue === 'yellow') assert.ok(isYellow(c), `${where}: ${q} is yellow (${show(c)})`);
    else assertHue(c, hue, `${where}: ${q}`);
  }
}

test('a face shows its tile, turned and mirrored, sharp at levels 0 and 2; pixels painted show at once; undo shows the colour again; materials glow and shine', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await run(page, { op: 'new' });
    await run(page, { op: 'setNewCube', color: [1, 1, 1, 1] });
    await run(page, { op: 'addCube', x: 0, y: 0, z: 0 });
    const loaded = await run(page, { op: 'loadTexture', png: atlasPng().toString('base64'), tileSize: 16 });
    assert.equal(loaded.ok, true, JSON.stringify(loaded));
    assert.equal((await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tile: [0, 0] })).ok, true);
    // The cube framed: its front face seen at an angle.
    await page.evaluate(() => window.bricklayer.run({ op: 'setSubdivLevel', level: 0 }));
    await menu(page, 'menu.View', 'view.frame_all');
    await drawn(page);
    await screenshot(page, 'textures-front-level0');
    await quadrants(page, 'level 0', { tl: 'red', tr: 'blue', bl: 'green', br: 'yellow' });
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tileRotation: 1 });  // a quarter turn counter-clockwise
    await drawn(page);
    await quadrants(page, 'turned', { bl: 'red', tl: 'blue', br: 'green', tr: 'yellow' });
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tileRotation: 0, tileMirror: true });
    await drawn(page);
    await quadrants(page, 'mirrored', { tr: 'red', tl: 'blue', br: 'green', bl: 'yellow' });
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tileMirror: false });
    // Level 2 (a block stays flat): each subdivided quad shows its part of the tile.
    await run(page, { op: 'setSubdivLevel', level: 2 });
    await drawn(page);
    await screenshot(page, 'textures-front-level2');
    await quadrants(page, 'level 2', { tl: 'red', tr: 'blue', bl: 'green', br: 'yellow' });
    // Sharp: just either side of the middle line between red and blue, no blend.
    const left = await colourAt(page, front(0.47, 0.75)), right = await colourAt(page, front(0.53, 0.75));
    assertHue(left, 'red', 'left of the middle');
    assertHue(right, 'blue', 'right of the middle');
    // A pixel stroke (the red quadrant painted black) shows at once, and undoes.
    const pixels = [];
    for (let y = 0; y < 8; ++y) for (let x = 0; x < 8; ++x) pixels.push([x, y, [0, 0, 0, 1]]);
    assert.equal((await run(page, { op: 'paintPixels', tile: [0, 0], pixels })).ok, true);
    await drawn(page);
    const painted = await colourAt(page, front(0.25, 0.75));
    assert.ok(Math.max(...painted) < 60, `the painted quadrant is black (${show(painted)})`);
    await page.evaluate(() => window.bricklayer.undo());
    await drawn(page);
    assertHue(await colourAt(page, front(0.25, 0.75)), 'red', 'after undo of the stroke');
    // The white tile leaves the face's own colour; undoing the texture shows the plain colour.
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tile: [1, 0], color: [0, 0.8, 0, 1] });
    await drawn(page);
    assertHue(await colourAt(page, front(0.25, 0.75)), 'green', 'a white tile tinted green');
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'front']], tile: [0, 0], color: [1, 1, 1, 1] });
    await run(page, { op: 'new' });
    await page.evaluate(() => window.bricklayer.undo());  // back to the textured cube
    await drawn(page);
    await quadrants(page, 'after new and undo', { tl: 'red', br: 'yellow' });
    // An emissive face glows whatever the light: the right face, turned from the light, is brighter
    // with the emit material than without; a metal face's colour is its material's.
    const side = [1, 0.375, 0.625];  // inside a level-2 quad (its edges are drawn)
    const unlit = await colourAt(page, side);
    await run(page, { op: 'defineMaterial', name: 'lamp', preset: 'emit', emissive: [1, 1, 1] });
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'right']], material: 'lamp' });
    await drawn(page);
    const glowing = await colourAt(page, side);
    assert.ok(Math.min(...glowing) > 240 && Math.min(...glowing) > Math.max(...unlit) + 20,
      `the emissive face glows (${show(glowing)}; before ${show(unlit)})`);
    await run(page, { op: 'defineMaterial', name: 'gold', preset: 'metal', baseColor: [1, 0.75, 0.1, 1] });
    await run(page, { op: 'setFaces', faces: [[0, 0, 0, 'right']], material: 'gold' });
    await drawn(page);
    const gold = await colourAt(page, side);
    assert.ok(gold[0] > gold[2] + 40 && gold[1] > gold[2] + 20, `the metal face is gold (${show(gold)})`);
    await screenshot(page, 'textures-materials');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});

test('the example with an atlas and materials opens with its tiles and materials as saved, and draws at level 1', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    const opened = await page.evaluate(async () => {
      const bytes = new Uint8Array(await (await fetch('examples/lantern-house.brl')).arrayBuffer());
      return window.bricklayer.open(bytes, 'lantern-house.brl');
    });
    assert.equal(opened.ok, true, JSON.stringify(opened));
    assert.equal((await page.evaluate(() => window.bricklayer.stats())).cubes, 83);
    const lamp = await run(page, { op: 'pickColor', face: [2, 4, 2, 'top'] });
    assert.deepEqual([lamp.tile, lamp.material], [[3, 0], 'lamp']);
    const wall = await run(page, { op: 'pickColor', face: [0, 1, 4, 'front'] });
    assert.deepEqual([wall.tile, wall.material], [[0, 0], null]);
    await run(page, { op: 'setSubdivLevel', level: 1 });
    await menu(page, 'menu.View', 'view.frame_all');
    await drawn(page);
    await screenshot(page, 'textures-lantern-house');
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
