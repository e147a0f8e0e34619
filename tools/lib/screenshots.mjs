// The README's screenshots, taken of the editor as it is built now (tools/screenshots):
//   docs/images/editor.png  1280 x 800 with a mouse: the spaceship at level 2, a face selected
//   docs/images/phone.png   390 x 844 by finger: the phone layout with its one toolbar row
// Run under tests/e2e/run.sh --script (it serves build/web and sets BL_E2E_URL).
import path from 'node:path';
import { openEditor, nextFrames, root, waitAsleep } from '../../tests/e2e/helpers.mjs';

const out = path.join(root, 'docs/images');
async function take(options, file, prepare) {
  const { browser, page, errors } = await openEditor({ ...options, antialias: true, fresh: true });
  try {
    await prepare(page);
    await nextFrames(page, 4);
    await waitAsleep(page);
    await page.screenshot({ path: path.join(out, file) });
    if (errors.length) throw new Error(`${file}: ${errors.join('\n')}`);
    console.log(`wrote docs/images/${file}`);
  } finally {
    await browser.close();
  }
}
const run = (page, command) => page.evaluate((c) => window.bricklayer.run(c), command);

await take({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 }, 'editor.png', async (page) => {
  // The top face of the highest cube (the model's own BRL text says where its cubes are).
  const cubes = await page.evaluate(() => new TextDecoder().decode(window.bricklayer.export('brl')).split('\n')
    .filter((l) => l.startsWith('cube ')).map((l) => l.split(/\s+/).slice(1, 4).map(Number)));
  const top = cubes.reduce((a, b) => (b[1] > a[1] ? b : a));
  const selected = await run(page, { op: 'select', faces: [[...top, 'top']] });
  if (!selected.ok) throw new Error(JSON.stringify(selected));
  await run(page, { op: 'setSubdivLevel', level: 2 });  // (after: the BRL text of a level is a mesh)
});
await take({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, hasTouch: true }, 'phone.png', async (page) => {
  await run(page, { op: 'setSubdivLevel', level: 1 });
});
