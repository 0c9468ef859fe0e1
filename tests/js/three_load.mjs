// Loads every glTF/GLB file isokit writes in three.js (GLTFLoader with DRACOLoader and
// MeshoptDecoder), in a page served from localhost to headless Chromium driven by playwright-core.
// The page reports per file the kind of object, vertex and triangle counts and every position and
// normal in world space; this script compares them with what isokit wrote. The page may only
// reach this server: any other request is aborted, so nothing is fetched from the network.
import { need, manifest, expected, compare, servePage, launchChromium, openPage } from './common.mjs';

await need('three', 'playwright-core');

const dir = process.argv[2];
const entries = manifest(dir);

const page_html = `<!doctype html><html><head><meta charset="utf-8"><title>isokit export check</title>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
</head><body><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
const loader = new GLTFLoader();
const draco = new DRACOLoader();
draco.setDecoderPath('/three/examples/jsm/libs/draco/');
loader.setDRACOLoader(draco);
loader.setMeshoptDecoder(MeshoptDecoder);
window.loadOne = async (url) => {
  const gltf = await loader.loadAsync(url);
  gltf.scene.updateMatrixWorld(true);
  const out = { objects: [], generator: gltf.asset.generator ?? null, extras: gltf.asset.extras ?? null };
  const v = new THREE.Vector3(), n = new THREE.Vector3(), normalMatrix = new THREE.Matrix3();
  gltf.scene.traverse((o) => {
    if (!o.isMesh && !o.isPoints) return;
    const g = o.geometry, p = g.attributes.position, q = g.attributes.normal;
    normalMatrix.getNormalMatrix(o.matrixWorld);
    const positions = [], normals = [];
    for (let i = 0; i < p.count; ++i) {
      v.fromBufferAttribute(p, i).applyMatrix4(o.matrixWorld);
      positions.push(v.x, v.y, v.z);
      if (q) {
        n.fromBufferAttribute(q, i).applyMatrix3(normalMatrix).normalize();
        normals.push(n.x, n.y, n.z);
      }
    }
    out.objects.push({ kind: o.isPoints ? 'points' : 'mesh', vertices: p.count,
      triangles: o.isMesh ? (g.index ? g.index.count : p.count) / 3 : 0, positions, normals });
  });
  return out;
};
window.ready = true;
</script></body></html>`;

const server = await servePage(page_html, dir);

const browser = await launchChromium();
let failed = 0;
try {
  const { page, errors: pageErrors } = await openPage(browser, server.base);
  for (const entry of entries) {
    const problems = [];
    let r = null;
    try {
      r = await page.evaluate((url) => window.loadOne(url), `/files/${entry.file}`);
    } catch (e) {
      problems.push(`three.js could not load it: ${e.message.split('\n')[0]}`);
    }
    if (r) {
      const positions = r.objects.flatMap((o) => o.positions), normals = r.objects.flatMap((o) => o.normals);
      const triangles = r.objects.reduce((s, o) => s + o.triangles, 0);
      if (r.objects.some((o) => o.kind !== entry.kind)) problems.push(`three.js made ${r.objects.map((o) => o.kind)} of a ${entry.kind} file`);
      if (triangles !== entry.triangles) problems.push(`${triangles} triangles, expected ${entry.triangles}`);
      if (!r.generator?.startsWith('isokit')) problems.push(`asset.generator is ${r.generator}`);
      problems.push(...compare(entry, expected(dir, entry), Float32Array.from(positions), Float32Array.from(normals)));
      console.log(`${problems.length ? 'FAIL' : 'ok  '} ${entry.file}: ${positions.length / 3} vertices, ${triangles} triangles` +
        (problems.length ? `\n       ${problems.join('\n       ')}` : ''));
    } else {
      console.log(`FAIL ${entry.file}\n       ${problems.join('\n       ')}`);
    }
    if (problems.length) ++failed;
  }
  if (pageErrors.length) {
    console.log(`page errors:\n  ${pageErrors.join('\n  ')}`);
    ++failed;
  }
} finally {
  await browser.close();
  server.close();
}
if (failed) process.exit(1);
