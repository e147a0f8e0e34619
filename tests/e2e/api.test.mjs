// The JS API contract (docs/web.md): results, never exceptions; bytes in and out.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { openEditor, root } from './helpers.mjs';

test('window.bricklayer: run, load, export, exportFiles, stats, undo, redo', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const r = await page.evaluate(async () => {
      const b = window.bricklayer;
      const out = {};
      out.readyIsApi = (await window.bricklayerReady) === b;
      out.start = b.stats();
      out.unsavedAtStart = b.unsavedChanges();
      out.state0 = b.state();
      out.badJson = b.run('{nope');
      out.notObject = b.run('[1,2]');
      out.unknown = b.run({ op: 'fly' });
      out.badArg = b.run({ op: 'addCube', x: 'a', y: 0, z: 0 });
      out.noArg = b.run();
      out.newModel = b.run({ op: 'new' });
      out.add = b.run('{"op":"addCube","x":0,"y":0,"z":0,"nx":2,"ny":1,"nz":1}');
      out.afterAdd = b.stats();
      out.unsavedAfterAdd = b.unsavedChanges();
      out.state1 = b.state();
      out.undo = b.undo();
      out.afterUndo = b.stats().cubes;
      out.redo = b.redo();
      out.afterRedo = b.stats().cubes;
      out.redoAgain = b.redo();
      const glb = b.export('glb');
      out.glbMagic = glb instanceof Uint8Array ? new TextDecoder().decode(glb.slice(0, 4)) : glb;
      const obj = b.exportFiles('obj', { baseName: 'box' });
      out.objNames = Array.isArray(obj) ? obj.map((f) => f.name) : obj;
      out.objText = Array.isArray(obj) ? new TextDecoder().decode(obj[0].bytes).includes('mtllib box.mtl') : false;
      out.stlSize = b.export('stl', { scale: 10 }).length;
      out.badFormat = b.export('dwg');
      out.badOptions = b.export('glb', '{oops');
      out.loadNoName = b.load(new Uint8Array([1]), '');
      out.loadBad = b.load(new Uint8Array([1, 2, 3]), 'x.brl');
      out.loadNotBytes = b.load(42, 'x.brl');
      out.afterBad = b.stats().cubes;
      out.rects = b._widgetRects().length;
      out.debug = Object.keys(b._debug());
      return out;
    });
    assert.equal(r.readyIsApi, true, 'bricklayerReady resolves to window.bricklayer');
    assert.equal(r.start.ok, true);
    for (const k of ['cubes', 'vertices', 'edges', 'faces', 'triangles', 'shells', 'closed', 'manifold', 'oriented', 'volume', 'bbox'])
      assert.ok(k in r.start, `stats() has ${k}`);
    for (const k of ['badJson', 'notObject', 'unknown', 'badArg', 'noArg', 'redoAgain', 'badFormat', 'badOptions', 'loadNoName', 'loadBad', 'loadNotBytes']) {
      assert.equal(r[k].ok, false, `${k} is a failed result`);
      assert.equal(typeof r[k].error, 'string', `${k} has a message`);
    }
    assert.equal(r.unsavedAtStart, false, 'the model as opened has no unsaved changes');
    assert.equal(r.unsavedAfterAdd, true, 'an edit is an unsaved change');
    assert.equal(r.state0.ok, true);
    assert.ok(r.state1.revision > r.state0.revision, 'state().revision bumps on edits');
    assert.equal(r.state1.canUndo, true);
    assert.equal(r.state1.undoLabel.length > 0, true);
    assert.equal(r.add.ok, true);
    assert.equal(r.afterAdd.cubes, 2);
    assert.deepEqual(r.afterAdd.bbox, { min: [0, 0, 0], max: [2, 1, 1] });
    assert.equal(r.undo.ok, true);
    assert.equal(r.afterUndo, 0);
    assert.equal(r.redo.ok, true);
    assert.equal(r.afterRedo, 2);
    assert.equal(r.glbMagic, 'glTF');
    assert.deepEqual(r.objNames, ['box.obj', 'box.mtl']);
    assert.equal(r.objText, true);
    assert.equal(r.stlSize, 84 + 50 * 20, 'binary STL of 2 cubes (20 triangles)');
    assert.equal(r.afterBad, 2, 'a failed load changes nothing');
    assert.ok(r.rects > 10, 'widget rects');
    assert.ok(r.debug.includes('camera') && r.debug.includes('jsApi'));

    // load() of a real file from bytes.
    const chair = fs.readFileSync(path.join(root, 'examples/chair.brl'));
    const loaded = await page.evaluate((bytes) => window.bricklayer.load(new Uint8Array(bytes), 'chair.brl'), [...chair]);
    assert.equal(loaded.ok, true, JSON.stringify(loaded));
    assert.equal((await page.evaluate(() => window.bricklayer.stats())).cubes, 48);
    assert.equal(await page.evaluate(() => window.bricklayer.unsavedChanges()), false, 'a freshly loaded model is saved');
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
