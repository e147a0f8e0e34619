// Checks a .glb or .gltf with the Khronos glTF validator (tests/node_modules/gltf-validator).
// Usage: node validate-gltf.mjs FILE...
// Passes when the report has 0 errors and 0 warnings; "unused object" infos count as errors.
// On failure it prints the report's issues and exits 1.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const moduleFile = path.join(here, '..', 'node_modules', 'gltf-validator', 'module.mjs');
if (!fs.existsSync(moduleFile)) {
  console.error(`gltf-validator is missing: expected ${moduleFile} (run npm ci in tests/)`);
  process.exit(2);
}
const validator = await import(pathToFileURL(moduleFile).href);

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate-gltf.mjs FILE...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  const buf = fs.readFileSync(file);
  const report = await validator.validateBytes(new Uint8Array(buf), {
    uri: path.basename(file),
    maxIssues: 100,
    severityOverrides: { UNUSED_OBJECT: 0 },
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  });
  const i = report.issues;
  const summary = `${file}: errors ${i.numErrors}, warnings ${i.numWarnings}, infos ${i.numInfos}, hints ${i.numHints}`;
  if (i.numErrors !== 0 || i.numWarnings !== 0) {
    failed = true;
    console.error(summary);
    console.error(JSON.stringify(report, null, 2));
  } else {
    console.log(summary + (i.messages.length ? ' ' + JSON.stringify(i.messages.map((m) => m.code)) : ''));
  }
}
process.exit(failed ? 1 : 0);
