// Memory is never fatal (issue 28): a random sequence of commands through the JS API, in the
// real wasm build - modelling and post-processing, repeated subdivisions and big batches among
// them, exports and reopens too - for BL_MEMORY_SECONDS (20 s in the suite; `BL_MEMORY_SECONDS=300
// tests/e2e/run.sh --only memory` soaks it for minutes, BL_MEMORY_SEED=N another sequence). No page error, no stopped editor, no closed tab; every refusal
// says why; after a refusal a small edit works, and undo from there gives back the state from
// before the refusal exactly.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor } from './helpers.mjs';

const seconds = Number(process.env.BL_MEMORY_SECONDS || 20);
// The random sequence's seed (BL_MEMORY_SEED=N runs another one; the suite's is fixed).
const seed0 = Number(process.env.BL_MEMORY_SEED || 12345);

test(`random commands for ${seconds} s, repeated subdivisions among them: refused with a message, never fatal`, async () => {
  const { browser, page, errors } = await openEditor({ viewport: { width: 800, height: 600 } });
  try {
    const result = await page.evaluate(async ([seconds, seed0]) => {
      const bl = window.bricklayer;
      let seed = seed0;
      const rnd = (n) => ((seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) >>> 8) % n;
      const stop = performance.now() + seconds * 1000;
      const problems = [], refusals = {};
      let commands = 0, refused = 0, maxFaces = 0;
      const modelling = [
        () => ({ op: 'addCube', x: rnd(40) - 20, y: rnd(10), z: rnd(40) - 20, nx: 1 + rnd(60), ny: 1 + rnd(30), nz: 1 + rnd(60) }),
        () => ({ op: 'addCube', x: rnd(20), y: rnd(20), z: rnd(20) }),
        () => ({ op: 'setSubdivLevel', level: rnd(5) }),
        () => ({ op: 'setSubdivLevel', level: 4 }),
        () => ({ op: 'selectAll' }),
        () => ({ op: 'extrude' }),
        () => ({ op: 'setFaces', preset: ['block', 'sphere', 'octahedron'][rnd(3)] }),
        () => ({ op: 'enterPostProcessing', level: rnd(4) }),
        () => ({ op: 'enterPostProcessing', level: 3 + rnd(2) }),
        () => ({ op: 'undo' }),
        () => ({ op: 'redo' }),
      ];
      const post = [
        () => ({ op: 'ppSubdivide', level: 1 + rnd(2) }),
        () => ({ op: 'ppSubdivide' }),
        () => ({ op: 'ppSubdivide', level: 3 }),
        () => ({ op: 'setSelectMode', mode: 'face' }),
        () => ({ op: 'selectAll' }),
        () => ({ op: 'ppSubdivideSelected' }),
        () => ({ op: 'ppColor', color: [rnd(256) / 255, 0.5, 0.5, 1] }),
        () => ({ op: 'setSelectMode', mode: 'vertex' }),
        () => ({ op: 'ppMove', y: 0.1 * (rnd(5) - 2) }),
        () => ({ op: 'ppScale', x: 1.1, z: 0.9 }),
        () => ({ op: 'undo' }),
        () => ({ op: 'backToModelling' }),
      ];
      // Besides commands: exports at any level (refused past their limit) and opens of what was
      // exported (refused before reading when too big).
      const exportOrOpen = () => {
        const format = ['glb', 'obj', 'stl'][rnd(3)];
        const out = bl.export(format, { subdiv: rnd(5) });
        if (!(out instanceof Uint8Array)) return out;
        if (format === 'glb' || rnd(3) !== 0) return { ok: true };
        const opened = bl.open(out, `exported.${format}`);
        return opened && typeof opened === 'object' && 'ok' in opened ? opened : { ok: true };
      };
      const phase = () => bl.stats().phase;
      while (performance.now() < stop) {
        const list = phase() === 'post-processing' ? post : modelling;
        const io = rnd(12) === 0;
        const cmd = io ? { op: 'export or open' } : list[rnd(list.length)]();
        const before = bl.stats();
        const r = io ? exportOrOpen() : bl.run(cmd);
        ++commands;
        if (!r || typeof r !== 'object') { problems.push(`${JSON.stringify(cmd)} answered ${r}`); break; }
        if (!r.ok) {
          if (!r.error) problems.push(`${JSON.stringify(cmd)} refused without a message`);
          const key = r.error.replace(/[\d.,]+/g, 'N');
          refusals[key] = (refusals[key] || 0) + 1;
          if (/would give|out of memory/.test(r.error)) {
            ++refused;
            // A refusal changed nothing; a small edit works, and its undo gives that state back.
            const now = bl.stats();
            if (JSON.stringify(now) !== JSON.stringify(before)) problems.push(`${JSON.stringify(cmd)} refused but changed the model`);
            const small = now.phase === 'post-processing' ? { op: 'ppColor', color: [1, 0, 0, 1] } : { op: 'addCube', x: 500, y: 0, z: 500 };
            if (now.phase === 'post-processing') {
              bl.run({ op: 'setSelectMode', mode: 'face' });
              bl.run({ op: 'selectAll' });
            }
            const s = bl.run(small);
            if (!s.ok) problems.push(`after "${r.error}", ${small.op} failed: ${s.error}`);
            else {
              bl.run({ op: 'undo' });
              if (JSON.stringify(bl.stats()) !== JSON.stringify(now)) problems.push(`undo after ${small.op} did not give back the state`);
            }
          }
        }
        const s = bl.stats();
        if (!s.ok) problems.push(`stats() after ${JSON.stringify(cmd)}: ${s.error}`);
        maxFaces = Math.max(maxFaces, s.faces || 0);
        if (bl._metrics.stopped) { problems.push(`stopped: ${bl._metrics.stopped}`); break; }
        // Let frames run now and then (uploads, builds): a failure there must not stop the editor.
        if (commands % 8 === 0) await new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)));
      }
      return { commands, refused, maxFaces, problems, refusals, heap: Module.HEAPU8.length };
    }, [seconds, seed0]);
    console.log(`# seed ${seed0}: ${result.commands} commands, ${result.refused} refused for their size, at most ${result.maxFaces} faces, heap ${result.heap} bytes`);
    console.log(`# refusals: ${JSON.stringify(result.refusals)}`);
    assert.deepEqual(result.problems, [], 'what went wrong');
    assert.ok(result.commands > 20, `commands ran (${result.commands})`);
    const alive = await page.evaluate(() => window.bricklayer.run({ op: 'selectNone' }));
    assert.equal(alive.ok, true, 'the editor still answers');
    assert.deepEqual(errors, [], 'no page or console error');
  } finally {
    await browser.close();
  }
});
