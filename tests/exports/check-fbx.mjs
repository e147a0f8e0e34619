// Checks our FBX export with an independent reader, three.js's FBXLoader (tests/node_modules/three;
// its fflate comes with three): the model is converted by the CLI to .fbx and to .glb, and the
// FBX as three.js reads it must have the GLB's triangle count, one material per GLB material
// (one per distinct colour, the glTF export being checked by gltf-validator) with the same
// colours, and the GLB's bounding box (one cube = 1 m = one three.js unit; the loader keeps
// UnitScaleFactor in userData and does not scale).
// Usage: node check-fbx.mjs --cli CLI --model FILE.brl --level N --out DIR
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const threeDir = path.join(here, '..', 'node_modules', 'three');
if (!fs.existsSync(threeDir)) {
  console.error(`three is missing: expected ${threeDir} (run npm ci in tests/)`);
  process.exit(2);
}
const THREE = await import(pathToFileURL(path.join(threeDir, 'build', 'three.module.js')).href);
const { FBXLoader } = await import(pathToFileURL(path.join(threeDir, 'examples', 'jsm', 'loaders', 'FBXLoader.js')).href);

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['cli', 'model', 'level', 'out'])
  if (!args[k]) { console.error('usage: node check-fbx.mjs --cli CLI --model FILE.brl --level N --out DIR'); process.exit(2); }

fs.mkdirSync(args.out, { recursive: true });
const base = path.join(args.out, `${path.basename(args.model, '.brl')}.L${args.level}`);
for (const ext of ['fbx', 'glb']) execFileSync(args.cli, ['convert', args.model, `${base}.${ext}`, '--subdiv', String(args.level)]);

// The reference: the GLB's JSON chunk.
const glb = fs.readFileSync(`${base}.glb`);
const gltf = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString('utf8'));
const prims = gltf.meshes[0].primitives;
const wantTriangles = prims.reduce((n, p) => n + gltf.accessors[p.indices].count / 3, 0);
const pos = gltf.accessors[prims[0].attributes.POSITION];
const toSrgb = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055);
const wantColours = gltf.materials.map((m) => m.pbrMetallicRoughness.baseColorFactor.slice(0, 3).map(toSrgb));

// Silence the loader's notes on what it does not use (no textures, no animation).
const warn = console.warn;
console.warn = () => {};
const fbx = fs.readFileSync(`${base}.fbx`);
const group = new FBXLoader().parse(fbx.buffer.slice(fbx.byteOffset, fbx.byteOffset + fbx.length), '');
console.warn = warn;

const problems = [];
let triangles = 0;
const materials = new Set();
group.traverse((o) => {
  if (!o.isMesh) return;
  const g = o.geometry;
  triangles += (g.index ? g.index.count : g.attributes.position.count) / 3;
  for (const m of Array.isArray(o.material) ? o.material : [o.material]) materials.add(m);
  if (!g.attributes.normal) problems.push('a mesh without normals');
});
if (triangles !== wantTriangles) problems.push(`triangles ${triangles}, want ${wantTriangles}`);
if (materials.size !== gltf.materials.length) problems.push(`materials ${materials.size}, want ${gltf.materials.length}`);
// Every material's colour is one of the model's (three.js keeps it in its linear working space).
for (const m of materials) {
  const c = m.color.clone().convertLinearToSRGB();
  if (!wantColours.some((w) => Math.abs(w[0] - c.r) < 1 / 255 && Math.abs(w[1] - c.g) < 1 / 255 && Math.abs(w[2] - c.b) < 1 / 255))
    problems.push(`material colour ${c.r} ${c.g} ${c.b} is none of the model's`);
}
if (group.userData.unitScaleFactor !== 100) problems.push(`UnitScaleFactor ${group.userData.unitScaleFactor}, want 100 (metres)`);
group.updateMatrixWorld(true);
const box = new THREE.Box3().setFromObject(group);
for (const [i, k] of ['x', 'y', 'z'].entries()) {
  if (Math.abs(box.min[k] - pos.min[i]) > 1e-5 || Math.abs(box.max[k] - pos.max[i]) > 1e-5)
    problems.push(`bounding box ${k}: ${box.min[k]}..${box.max[k]}, want ${pos.min[i]}..${pos.max[i]}`);
}
if (problems.length) {
  console.error(`${base}.fbx:\n  ` + problems.join('\n  '));
  process.exit(1);
}
console.log(`${base}.fbx: ${triangles} triangles, ${materials.size} materials, box ${box.min.toArray()} .. ${box.max.toArray()}: ok`);
