// The world bounds three.js gives a glTF/GLB file (GLTFLoader, Box3 over every vertex of the scene
// in headless Chromium) must be those the file declares: each POSITION accessor's min/max box
// through the node matrices, the same figure tests/blender/head_scan.py holds Blender to.
// Usage: node three_bounds.mjs FILE.glb|FILE.gltf
import path from 'node:path';
import { need, loadGltf, servePage, launchChromium, openPage } from './common.mjs';

await need('three', 'playwright-core');

const file = process.argv[2];
if (!file) {
  console.error('usage: node three_bounds.mjs FILE.glb|FILE.gltf');
  process.exit(2);
}
const dir = path.dirname(path.resolve(file)), name = path.basename(file);

// The declared bounds: column-major node matrices, applied to the 8 corners of each accessor box.
function declaredBounds({ json }) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const multiply = (a, b) => {
    const c = new Array(16).fill(0);
    for (let col = 0; col < 4; ++col)
      for (let row = 0; row < 4; ++row)
        for (let k = 0; k < 4; ++k) c[4 * col + row] += a[4 * k + row] * b[4 * col + k];
    return c;
  };
  const visit = (index, parent) => {
    const node = json.nodes[index];
    const m = multiply(parent, node.matrix ?? [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
    for (const prim of node.mesh !== undefined ? json.meshes[node.mesh].primitives : []) {
      const acc = json.accessors[prim.attributes.POSITION];
      for (let corner = 0; corner < 8; ++corner) {
        const p = [0, 1, 2].map((a) => ((corner >> a) & 1 ? acc.max[a] : acc.min[a]));
        for (let r = 0; r < 3; ++r) {
          const v = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
          lo[r] = Math.min(lo[r], v), hi[r] = Math.max(hi[r], v);
        }
      }
    }
    for (const child of node.children ?? []) visit(child, m);
  };
  for (const root of json.scenes[json.scene ?? 0].nodes) visit(root, [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  return { min: lo, max: hi };
}

const pageHtml = `<!doctype html><html><head><meta charset="utf-8"><title>isokit bounds check</title>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
</head><body><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.bounds = async (url) => {
  const gltf = await new GLTFLoader().loadAsync(url);
  gltf.scene.updateMatrixWorld(true);
  let meshes = 0;
  gltf.scene.traverse((o) => { meshes += o.isMesh ? 1 : 0; });
  const box = new THREE.Box3().setFromObject(gltf.scene, true);  // precise: every vertex
  return { meshes, min: box.min.toArray(), max: box.max.toArray() };
};
window.ready = true;
</script></body></html>`;

const server = await servePage(pageHtml, dir);
const browser = await launchChromium();
const problems = [];
try {
  const { page, errors } = await openPage(browser, server.base);
  const got = await page.evaluate((url) => window.bounds(url), `/files/${encodeURIComponent(name)}`);
  const want = declaredBounds(loadGltf(dir, name));
  const off = Math.max(...[0, 1, 2].flatMap((a) => [Math.abs(got.min[a] - want.min[a]), Math.abs(got.max[a] - want.max[a])]));
  const show = (b) => `[${b.min.map((v) => v.toFixed(4))}] .. [${b.max.map((v) => v.toFixed(4))}]`;
  console.log(`three.js: ${got.meshes} mesh(es), bounds ${show(got)} (glTF axes, +Y up); declared ${show(want)}`);
  if (got.meshes < 1) problems.push('three.js made no mesh');
  if (!(off <= 1e-6)) problems.push(`bounds differ from the declared ones by ${off}`);
  problems.push(...errors.map((e) => `page error: ${e}`));
} finally {
  await browser.close();
  server.close();
}
if (problems.length) {
  console.log(`FAIL ${file}\n  ${problems.join('\n  ')}`);
  process.exit(1);
}
console.log(`ok   ${file}`);
