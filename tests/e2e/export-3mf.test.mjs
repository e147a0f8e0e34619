// File > Export > 3MF as a browser download: a zip (signature PK\3\4) whose parts Python's
// zipfile reads with correct CRCs, holding 3D/3dmodel.model with the triangles of stats();
// read with lib3mf too (check_3mf) when the native build has made it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { openEditor, stats, saveDownload, root, exportThroughMenu } from './helpers.mjs';

// The parts and a few facts of the model XML, by Python's zipfile (independent of our writer).
const readPackage = `
import json, re, sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    bad = z.testzip()
    model = z.read("3D/3dmodel.model").decode()
    print(json.dumps({"names": z.namelist(), "bad": bad, "unit": re.search(r'unit="([a-z]+)"', model).group(1),
                      "triangles": model.count("<triangle ")}))
`;

test('File > Export > 3MF downloads a 3MF package of the model', async () => {
  const { browser, page, errors } = await openEditor();
  try {
    const s = await stats(page);
    assert.ok(s.triangles > 0);
    const [download] = await exportThroughMenu(page, 'file.export_3mf');
    assert.match(download.suggestedFilename(), /\.3mf$/);
    const file = await saveDownload(download);
    const bytes = fs.readFileSync(file);
    assert.deepEqual([...bytes.subarray(0, 4)], [0x50, 0x4b, 3, 4], 'a zip: starts with PK\\3\\4');
    assert.ok(bytes.includes(Buffer.from('3D/3dmodel.model')), 'names 3D/3dmodel.model');

    const pkg = JSON.parse(execFileSync('python3', ['-c', readPackage, file], { encoding: 'utf8' }));
    assert.deepEqual(pkg.names.sort(), ['3D/3dmodel.model', '[Content_Types].xml', '_rels/.rels']);
    assert.equal(pkg.bad, null, 'every CRC-32 is right');
    assert.equal(pkg.unit, 'millimeter');
    assert.equal(pkg.triangles, s.triangles, 'the triangles of stats()');

    const check3mf = path.join(root, 'build/native/tests/exports/check_3mf');
    if (fs.existsSync(check3mf)) {
      const r = JSON.parse(execFileSync(check3mf, [file], { encoding: 'utf8' }));
      assert.equal(r.objects, 1);
      assert.equal(r.triangles, s.triangles);
      assert.equal(r.closed, true, 'every edge in two triangles of opposite orientation');
      assert.ok(Math.abs(r.volume - s.volume) < 5e-3 * s.volume, `lib3mf volume ${r.volume}, stats ${s.volume}`);
      assert.equal(r.uncolored, 0);
      assert.ok(r.colors.length > 0);
    } else {
      console.log(`# ${check3mf} not built: the download was not read with lib3mf`);
    }
    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    await browser.close();
  }
});
