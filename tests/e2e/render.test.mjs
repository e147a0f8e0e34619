// What the view draws, read back from the screen: every face where it is and in its colour, the
// selection's red, a translucent colour blended, after local edits, a level change and in
// post-processing, on a 24-unit entity with a cube on it; and a floor drawn in many chunks of
// slots (each chunk its own vertex arrays), every part in its place, also after an edit made the
// GPU buffers grow. And frames read no GL state that WebGL fetches from the GPU process.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, menu, press, nextFrames, project, meanColour, screenshot, decodePng, drawn, colourAt, show, assertHue } from './helpers.mjs';

const run = (page, cmd) => page.evaluate((c) => window.bricklayer.run(c), cmd);

function assertBackground(c, what) {
  assert.ok(Math.max(...c) - Math.min(...c) < 14 && c[0] > 40 && c[0] < 110, `${what} shows the background (${show(c)})`);
}

// Top faces: the entity's at y = 1 (x = 0..24), the cube's on it at y = 2 (x = 6..7); z = 0..1.
const entityLeft = [1.5, 1, 0.5], entityRight = [20.5, 1, 0.5], cubeTop = [6.5, 2, 0.5], air = [15, 3.2, 0.5];

test('the view draws each face where it is in its colour, the selection red and a translucent colour blended, through edits, levels and post-processing', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await run(page, { op: 'new' });
    await run(page, { op: 'addCube', x: 0, y: 0, z: 0, nx: 24, ny: 1, nz: 1 });
    await run(page, { op: 'setSelectMode', mode: 'body' });
    await run(page, { op: 'selectAll' });
    assert.equal((await run(page, { op: 'mergeCubes' })).ok, true);
    await run(page, { op: 'setFaces', color: [0.9, 0.12, 0.1, 1] });
    await run(page, { op: 'addCube', x: 6, y: 1, z: 0 });
    await run(page, { op: 'select', cubes: [[6, 1, 0]] });
    await run(page, { op: 'setFaces', color: [0.15, 0.8, 0.2, 1] });
    await run(page, { op: 'selectNone' });
    await run(page, { op: 'setSubdivLevel', level: 1 });
    await page.mouse.move(640, 400);
    await press(page, 'f');
    await drawn(page);
    await screenshot(page, 'render-level1');
    assertHue(await colourAt(page, entityLeft), 'red', 'the entity near its left end');
    assertHue(await colourAt(page, entityRight), 'red', 'the entity near its right end');
    assertHue(await colourAt(page, cubeTop), 'green', 'the cube on it');
    assertBackground(await colourAt(page, air), 'the air above the entity');

    // Selected: red stripes over the green; then a new colour, one slot's texels rewritten.
    await run(page, { op: 'select', cubes: [[6, 1, 0]] });
    await drawn(page);
    assertHue(await colourAt(page, cubeTop), 'red', 'the selected cube');
    await run(page, { op: 'setFaces', color: [0.1, 0.2, 0.9, 1] });
    await run(page, { op: 'selectNone' });
    await drawn(page);
    assertHue(await colourAt(page, cubeTop), 'blue', 'the recoloured cube');
    assertHue(await colourAt(page, entityRight), 'red', 'the entity, untouched by that edit');

    // Translucent: the entity's red over the background, lighter and greyer than before.
    const opaque = await colourAt(page, entityRight);
    await run(page, { op: 'select', cubes: [[20, 0, 0]] });
    await run(page, { op: 'setFaces', color: [0.9, 0.12, 0.1, 0.35] });
    await run(page, { op: 'selectNone' });
    await drawn(page);
    const seeThrough = await colourAt(page, entityRight);
    assert.ok(seeThrough[0] > seeThrough[1] + 10, `still reddish (${show(seeThrough)})`);
    assert.ok(seeThrough[1] > opaque[1] + 10, `blended with what is behind (${show(opaque)} -> ${show(seeThrough)})`);
    await screenshot(page, 'render-translucent');

    // A level change uploads everything again; post-processing draws its own mesh. (At level 2
    // the subdivision edges crowd a small cube: off, so that its faces' colour shows.)
    await menu(page, 'menu.View', 'view.subdiv_edges');
    await run(page, { op: 'setSubdivLevel', level: 2 });
    await drawn(page);
    await screenshot(page, 'render-level2');
    assertHue(await colourAt(page, cubeTop), 'blue', 'the cube at level 2');
    assertHue(await colourAt(page, entityLeft), 'red', 'the entity at level 2');
    assertBackground(await colourAt(page, air), 'the air at level 2');
    assert.equal((await run(page, { op: 'enterPostProcessing', level: 1 })).ok, true);
    await drawn(page);
    await screenshot(page, 'render-post');
    assertHue(await colourAt(page, cubeTop), 'blue', 'the cube in post-processing');
    assertBackground(await colourAt(page, air), 'the air in post-processing');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

// The live surface's colours and selection are a texel per shell slot, read by the vertex's
// place in its chunk: a band of another colour and a selection, far from the first slots, show
// that each chunk reads its own slots' texels, on every row of the textures.
test('a floor of 1,600 cubes at level 2 is drawn whole in its colours: every chunk of slots in its place, and a cube added past them', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await run(page, { op: 'new' });
    await run(page, { op: 'addCube', x: 0, y: 0, z: 0, nx: 40, ny: 1, nz: 40 });
    await run(page, { op: 'setSelectMode', mode: 'body' });
    await run(page, { op: 'selectAll' });
    await run(page, { op: 'setFaces', color: [0.15, 0.75, 0.2, 1] });
    const band = [];
    for (let x = 30; x < 34; ++x) for (let z = 0; z < 40; ++z) band.push([x, 0, z]);
    await run(page, { op: 'select', cubes: band });
    await run(page, { op: 'setFaces', color: [0.1, 0.2, 0.9, 1] });
    await run(page, { op: 'selectNone' });
    await menu(page, 'menu.View', 'view.subdiv_edges');
    await menu(page, 'menu.View', 'view.cube_edges');
    // 3,360 shell faces of 16 quads each: drawn in chunks of 1,024 slots (16-bit indices).
    await run(page, { op: 'setSubdivLevel', level: 2 });
    await page.mouse.move(640, 400);
    await press(page, 'f');
    await drawn(page);
    await screenshot(page, 'render-floor');
    for (const x of [2.5, 20.5, 37.5])
      for (const z of [2.5, 20.5, 37.5]) assertHue(await colourAt(page, [x, 1, z]), 'green', `the floor at ${x}, ${z}`);
    for (const z of [2.5, 20.5, 37.5]) assertHue(await colourAt(page, [32, 1, z]), 'blue', `the blue band at z ${z}`);
    assertBackground(await colourAt(page, [20, 6, -6]), 'the air beyond the floor');
    // Selected: red on those cubes only.
    await run(page, { op: 'select', cubes: [[37, 0, 37], [37, 0, 2]] });
    await drawn(page);
    for (const z of [2.5, 37.5]) assertHue(await colourAt(page, [37.5, 1, z]), 'red', `the selected cube at z ${z}`);
    assertHue(await colourAt(page, [35.5, 1, 37.5]), 'green', 'the cube beside the selected one');
    await run(page, { op: 'selectNone' });

    // The GPU holds the slots up to the last live one: a cube added on the floor takes slots past
    // them (the layout's spare ones), so the buffers grow, copying what they held, and the new
    // faces are drawn in their colour with the floor as it was.
    await run(page, { op: 'addCube', x: 20, y: 1, z: 20 });
    await run(page, { op: 'select', cubes: [[20, 1, 20]] });
    await run(page, { op: 'setFaces', color: [0.9, 0.12, 0.1, 1] });
    await run(page, { op: 'selectNone' });
    await drawn(page);
    await screenshot(page, 'render-floor-grown');
    assertHue(await colourAt(page, [20.5, 2, 20.5]), 'red', 'the cube added on the floor');
    for (const x of [2.5, 37.5])
      for (const z of [2.5, 37.5]) assertHue(await colourAt(page, [x, 1, z]), 'green', `the floor at ${x}, ${z} after it grew`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

// Merging cubes into one entity after the surface is drawn: an edit that turns 24 slots into one
// 24 cubes long, whose texels and vertices are rewritten in place; then a paint of it.
test('an entity merged while the surface is shown is drawn to its ends', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await run(page, { op: 'new' });
    await run(page, { op: 'setSubdivLevel', level: 1 });
    await run(page, { op: 'addCube', x: 0, y: 0, z: 0, nx: 24, ny: 1, nz: 1 });
    await run(page, { op: 'setSelectMode', mode: 'body' });
    await run(page, { op: 'selectAll' });
    await run(page, { op: 'setFaces', color: [0.9, 0.12, 0.1, 1] });
    await run(page, { op: 'selectNone' });
    await page.mouse.move(640, 400);
    await press(page, 'f');
    await drawn(page);
    for (const p of [entityLeft, entityRight]) assertHue(await colourAt(page, p), 'red', `the row of cubes at x ${p[0]}`);
    await run(page, { op: 'selectAll' });
    assert.equal((await run(page, { op: 'mergeCubes' })).ok, true);
    await run(page, { op: 'selectNone' });
    await drawn(page);
    await screenshot(page, 'render-merged');
    for (const p of [entityLeft, entityRight]) assertHue(await colourAt(page, p), 'red', `the merged entity at x ${p[0]}`);
    assertBackground(await colourAt(page, air), 'the air above the entity');
    // A paint changes a colour and nothing else (no selection, so no tint to rewrite): the
    // slot's new texel goes up with its vertices.
    assert.equal((await run(page, { op: 'paint', color: [0.1, 0.2, 0.9, 1], faces: [[20, 0, 0, 'top']] })).ok, true);
    await drawn(page);
    for (const p of [entityLeft, entityRight]) assertHue(await colourAt(page, p), 'blue', `the painted entity at x ${p[0]}`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

// The live surface shares a vertex among the corners at a point of a slot's grid; a slot whose
// corners disagree across a crease inside it (an octahedron's edges) has zero normals, and the
// fragment shader lights each triangle by its own. Post-processing draws the same surface with a
// normal per corner: the two must look the same.
test('an octahedron, creased inside its faces, is drawn at level 2 as post-processing draws it', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await run(page, { op: 'new' });
    await run(page, { op: 'addCube', x: 0, y: 0, z: 0, nx: 4, ny: 4, nz: 4, preset: 'octahedron', color: [0.85, 0.65, 0.35, 1] });
    await run(page, { op: 'setSelectMode', mode: 'body' });
    await run(page, { op: 'selectAll' });
    assert.equal((await run(page, { op: 'mergeCubes' })).ok, true);
    await run(page, { op: 'selectNone' });
    await run(page, { op: 'setSubdivLevel', level: 2 });
    await page.mouse.move(640, 400);
    await press(page, 'f');
    await drawn(page);
    const view = (await page.evaluate(() => window.bricklayer._debug())).viewport;
    const grab = async () => decodePng(await page.screenshot({ clip: { x: view.x, y: view.y, width: view.w, height: view.h } }));
    const modelling = await grab();
    await screenshot(page, 'render-octahedron');
    assert.equal((await run(page, { op: 'enterPostProcessing' })).ok, true);
    await run(page, { op: 'setSelectMode', mode: 'none' });
    await drawn(page);
    const post = await grab();
    let model = 0, apart = 0;
    for (let i = 0; i < modelling.data.length; i += 4) {
      const [r, g, b] = [0, 1, 2].map((k) => post.data[i + k]);
      if (r > g + 40 && g > b + 20) ++model;  // the orange surface
      if (Math.max(...[0, 1, 2].map((k) => Math.abs(modelling.data[i + k] - post.data[i + k]))) > 25) ++apart;
    }
    assert.ok(model > 20000, `the octahedron fills the view (${model} orange pixels)`);
    assert.ok(apart < model / 100, `${apart} of ${model} pixels of the surface differ from post-processing's`);
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});

// WebGL answers most state queries from its own copy, but the blend state and the scissor box
// take a round trip to the GPU process, which answers once all queued work is done: read in
// every frame (ImGui's backend saves them to restore after drawing), they cost 1.3-7 ms a frame
// here and made the main thread wait for the GPU. The editor answers those itself
// (src/ui/imgui_gl_queries.h).
test('frames read no GL state that WebGL must fetch from the GPU process', async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  try {
    await page.evaluate(() => {
      const gl = WebGL2RenderingContext;
      const roundTrips = new Set([gl.BLEND_SRC_RGB, gl.BLEND_DST_RGB, gl.BLEND_SRC_ALPHA, gl.BLEND_DST_ALPHA,
        gl.BLEND_EQUATION_RGB, gl.BLEND_EQUATION_ALPHA, gl.SCISSOR_BOX]);
      window.glReads = { all: 0, roundTrips: 0 };
      const original = gl.prototype.getParameter;
      gl.prototype.getParameter = function (pname) {
        ++window.glReads.all;
        if (roundTrips.has(pname)) ++window.glReads.roundTrips;
        return original.call(this, pname);
      };
    });
    const frame0 = await page.evaluate(() => window.bricklayer._debug().frame);
    // Frames with the menus, a hover in the view, an edit and a translucent face drawn.
    await run(page, { op: 'addCube', x: 3, y: 0, z: 0 });
    await run(page, { op: 'select', cubes: [[3, 0, 0]] });
    await run(page, { op: 'setFaces', color: [0.2, 0.3, 0.9, 0.5] });
    for (const [x, y] of [[640, 400], [660, 420], [30, 10], [700, 380]]) {
      await page.mouse.move(x, y);
      await nextFrames(page, 2);
    }
    const reads = await page.evaluate(() => window.glReads);
    const frames = (await page.evaluate(() => window.bricklayer._debug().frame)) - frame0;
    assert.ok(frames >= 4, `frames were drawn (${frames})`);
    assert.ok(reads.all > 0, `the editor reads GL state at all (${reads.all} reads), so the count would see one`);
    assert.equal(reads.roundTrips, 0, `${reads.roundTrips} reads of the blend state or scissor box in ${frames} frames`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
  }
});
