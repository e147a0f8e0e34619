// The control walk (controls-*.test.mjs): presses every control of the editor, by mouse and by
// touch tap, in the modelling phase and in post-processing, with and without a selection (the
// states whose panels differ). One test file per state, so that the four quarters run beside
// each other (tests/e2e/run.sh starts them first). The controls are whatever
// `_widgetRects()` lists, plus whatever appears after pressing one (menu items, submenus,
// dialogs, batch fields): a new widget is covered without touching this test.
// After each press: frames keep coming, no page or console error, no "Bricklayer stopped", and
// stats() answers with a closed, manifold, oriented model; and in every state a press leads to,
// no control lies over another (unless in a popup above it) and nothing is cut off
// (layout-checks.mjs). One page for everything; a fresh page
// only after a failure.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { openEditor, rects, nextFrames, root, artifacts } from './helpers.mjs';
import { overlaps, clipped } from './layout-checks.mjs';

const chair = fs.readFileSync(path.join(root, 'examples/chair.brl'), 'utf8');

// The states whose panels differ: each set up through the JS API before every press that changed
// it. Within a phase the two states split the inputs between them: a control pressed by mouse in
// one is tapped by finger in the other, so every control gets both in each phase (and each state
// costs one walk, not two).
export const states = [
  { name: 'modelling, Face mode, a face selected', parity: 0, commands: [
    { op: 'setSelectMode', mode: 'face' }, { op: 'select', faces: [[0, 0, 0, 'bottom']] }] },
  { name: 'modelling, None mode, nothing selected', parity: 1, commands: [{ op: 'setSelectMode', mode: 'none' }] },
  { name: 'post-processing, Face mode, faces selected', parity: 0, commands: [
    { op: 'enterPostProcessing', level: 0 }, { op: 'setSelectMode', mode: 'face' }, { op: 'select', faces: [0, 1] }] },
  { name: 'post-processing, Vertex mode, a vertex selected', parity: 1, commands: [
    { op: 'enterPostProcessing', level: 0 }, { op: 'setSelectMode', mode: 'vertex' }, { op: 'select', vertices: [0] }] },
];
function inputFor(id, state) {
  let h = 0;
  for (const ch of id) h = (h * 31 + ch.charCodeAt(0)) >>> 0;
  return (h + state.parity) % 2 ? 'touch' : 'mouse';
}
const MAX_DEPTH = 3;
// Progress, one line a press (the test runner shows output only at the end).
let progress = null;
const log = (line) => fs.appendFileSync(progress, `${line}\n`);

// What a press may have changed: the model, the selection, an open popup or text field. Read in
// the page after `frames` more animation frames (one round trip: the walk's time is round trips,
// each a frame or more of a software GPU's drawing).
async function look(page, frames = 0) {
  return page.evaluate(async (count) => {
    for (let i = 0; i < count; ++i) await new Promise((resolve) => requestAnimationFrame(resolve));
    const bl = window.bricklayer, d = bl._debug(), st = bl.state(), s = bl.stats();
    return {
      frame: d.frame, popupOpen: d.popupOpen, textInput: d.textInput, stopped: bl._metrics.stopped || null,
      model: `${st.revision}/${st.selectionRevision}/${s.phase}/${s.subdivLevel}`, stats: s,
      rects: bl._widgetRects(),
    };
  }, frames);
}

function visibleOf(seen) {
  const map = new Map();
  for (const r of seen.rects) if (r.w >= 2 && r.h >= 2 && !map.has(r.id)) map.set(r.id, r);
  return map;
}

// Brings the page back to the state (only what a press changed): Escape leaves a text field and
// closes menus, popups, dialogs and help windows; the model and selection come from the JS API.
async function setUp(page, state, baseline, last = null) {
  // Mouse-sized controls throughout (a press of View > Control size > Finger is undone here):
  // finger-sized ones push panel controls out of sight, and the walk does not scroll.
  const resized = await page.evaluate(() => {
    const was = window.bricklayer._widgetRects().find((r) => r.id === 'menu.File');
    const wrong = !was || was.h > 30;
    if (wrong) window.bricklayer.setControlSize('mouse');
    return wrong;
  });
  let seen = resized ? await look(page, 2) : last || (await look(page));
  for (let i = 0; i < 3 && (seen.popupOpen || seen.textInput); ++i) {
    await page.keyboard.press('Escape');
    seen = await look(page, 1);
  }
  if (baseline && seen.model === baseline.model) return seen;
  const failed = await page.evaluate(([text, commands]) => {
    const bl = window.bricklayer;
    const out = [bl.run({ op: 'setSubdivLevel', level: 0 }), bl.load(text, 'chair.brl')];
    for (const c of commands) out.push(bl.run(c));
    return out.filter((r) => !r.ok);
  }, [chair, state.commands]);
  assert.deepEqual(failed, [], `setting up "${state.name}"`);
  return look(page, 1);
}

// ImGui sees the pointer move and the button go down in one frame and takes it as a press.
// Returns what the page looks like `settle` frames after the release (ImGui shows some results
// a frame later: a tab's content, a popup that is hidden for its first frame while it is sized).
async function press(page, r, input, button = 'left', settle = 1) {
  const x = r.x + r.w / 2, y = r.y + r.h / 2;
  if (input === 'touch' && button === 'left') {
    await page.touchscreen.tap(x, y);
    return look(page, 2 + settle);
  }
  await page.mouse.move(x, y);
  await page.mouse.down({ button });
  await nextFrames(page, 1);
  await page.mouse.up({ button });
  // A right click opens the view's context menu on the frame after the release.
  return look(page, (button === 'right' ? 2 : 1) + settle);
}

// Frames still come, nothing went wrong, and the model is sound.
function problemOf(seen, frameBefore, errors) {
  if (seen.stopped) return seen.stopped;
  if (errors.length) return errors.join(' | ');
  if (!(seen.frame > frameBefore)) return `no new frame (frame ${seen.frame}, was ${frameBefore})`;
  const s = seen.stats;
  if (!s.ok || !s.closed || !s.manifold || !s.oriented) return `model not sound: ${JSON.stringify(s)}`;
  return null;
}

// One page for the walk: device scale 0.25 (the same layout, a sixteenth of the pixels), and, as
// in every test, the editor drawing only the frames a press needs (openEditor's `settle`).
const openWalkEditor = () => openEditor({ viewport: { width: 1280, height: 960 }, deviceScaleFactor: 0.25, hasTouch: true });

// 960 px high: with a touch screen's Undo and Redo the toolbar takes two rows, and the walk does
// not scroll the side panel to the Post-processing tab's last controls.
// Walks the state states[index]; fails the test when a press broke the editor or a control in
// `mustPress` was not reached.
export async function walkControls(index, mustPress) {
  const phase = states[index].name.split(',').slice(0, 2).join(',');
  progress = path.join(artifacts, `controls-progress-${index}.log`);
  fs.writeFileSync(progress, '');
  let session = await openWalkEditor();
  const failures = [];
  const layoutProblems = new Map();  // problem -> the first press that showed it
  const pressedIds = new Set();
  const coverage = new Map();  // control -> "modelling by mouse", "post-processing by touch", ...
  let presses = 0;
  const start = Date.now();
  try {
    for (const state of [states[index]]) {
      {
        const baseline = await setUp(session.page, state, null);
        const baseIds = visibleOf(baseline);
        const queue = [...baseIds.keys()].map((id) => ({ id, path: [] }));
        // The view also has a right-click action (its context menu: Extrude, Delete, Mirror); first,
        // before a press of Swap views leaves the view showing the next cube (nothing to pick).
        if (baseIds.has('view')) queue.unshift({ id: 'view', path: [], button: 'right' });
        const known = new Set(baseIds.keys());
        let lastSeen = baseline;
        while (queue.length) {
          const { id, path: via, button = 'left' } = queue.shift();
          const input = button === 'right' ? 'mouse' : inputFor(id, state);
          const step = button === 'right' ? `${id} (right click)` : id;
          const where = `${state.name}, ${input}: ${[...via.map((p) => p.id), step].join(' > ')}`;
          try {
            let seen = await setUp(session.page, state, baseline, lastSeen);
            lastSeen = null;
            // Open what reveals it (a menu, a submenu, a toggle), unless it is already there.
            let now = visibleOf(seen);
            for (const parent of via) {
              if (now.has(id) || !now.has(parent.id)) break;
              seen = await press(session.page, now.get(parent.id), input, parent.button);
              now = visibleOf(seen);
            }
            const r = now.get(id);
            if (!r) {  // only reachable through a state this walk does not rebuild
              log(`unreachable ${where} (visible: ${[...now.keys()].filter((k) => !baseIds.has(k)).join(' ')}; popup ${seen.popupOpen})`);
              continue;
            }
            const after = await press(session.page, r, input, button);
            ++presses;
            pressedIds.add(step);
            const phase = state.name.split(',')[0];
            if (!coverage.has(step)) coverage.set(step, new Set());
            coverage.get(step).add(`${phase} by ${input}`);
            lastSeen = after;
            const problem = problemOf(after, seen.frame, session.errors);
            if (problem) throw new Error(problem);
            for (const p of [...overlaps(after.rects), ...clipped(after.rects)]) if (!layoutProblems.has(p)) layoutProblems.set(p, where);

            // What the press revealed comes next, while the state that shows it (a toggle such as
            // Batch, Build or Swap views stays as pressed) is still there.
            if (via.length + 1 < MAX_DEPTH) {
              const revealed = [];
              log(`   visible after: ${[...visibleOf(after).keys()].filter((k) => !baseIds.has(k)).join(' ')}`);
              for (const next of visibleOf(after).keys()) {
                if (known.has(next)) continue;
                known.add(next);
                revealed.push({ id: next, path: [...via, { id, button }] });
              }
              queue.unshift(...revealed);
            }
            log(`${((Date.now() - start) / 1000).toFixed(1)} s  ${where}${via.length + 1 < MAX_DEPTH ? '' : ' (deepest)'}`);
          } catch (e) {
            failures.push(`${where}: ${e.message.split('\n')[0]}`);
            log(`FAILED ${where}: ${e.message.split('\n')[0]}`);
            lastSeen = null;
            await session.browser.close().catch(() => {});
            session = await openWalkEditor();
          }
        }
      }
    }
  } finally {
    await session.browser.close();
  }
  const byTouch = [...coverage.values()].filter((c) => [...c].some((x) => x.endsWith('touch'))).length;
  console.log(`# ${phase}: pressed ${pressedIds.size} distinct controls (${byTouch} by touch, the others by mouse), ${presses} presses, in ${Math.round((Date.now() - start) / 1000)} s`);
  assert.deepEqual(failures, [], 'controls that broke the editor');
  assert.deepEqual([...layoutProblems].map(([p, where]) => `${p}, after ${where}`), [], 'controls covered or cut off');
  for (const id of mustPress) assert.ok(pressedIds.has(id), `the walk pressed ${id}`);
}
