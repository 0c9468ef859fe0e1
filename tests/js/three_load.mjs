// Loads every glTF/GLB file isokit writes in three.js (GLTFLoader with DRACOLoader and
// MeshoptDecoder), in a page served from localhost to headless Chromium driven by playwright-core.
// The page reports per file the kind of object, vertex and triangle counts and every position and
// normal in world space; this script compares them with what isokit wrote. The page may only
// reach this server: any other request is aborted, so nothing is fetched from the network.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { need, here, manifest, expected, compare } from './common.mjs';

await need('three', 'playwright-core');
const { chromium } = await import('playwright-core');

const dir = process.argv[2];
const entries = manifest(dir);
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.error(`no Chromium at ${chromiumPath}: install the Debian package chromium (scripts/setup.sh --test)`);
  process.exit(77);
}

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

const threeDir = path.join(here, 'node_modules', 'three');
const types = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream' };
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
  let file = null;
  if (url === '/page.html') {
    res.writeHead(200, { 'content-type': 'text/html' });
    return res.end(page_html);
  }
  if (url.startsWith('/three/')) file = path.join(threeDir, url.slice('/three/'.length));
  if (url.startsWith('/fixtures/')) file = path.join(dir, url.slice('/fixtures/'.length));
  if (!file || file.includes('..') || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
    res.writeHead(404);
    return res.end();
  }
  res.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const base = `http://127.0.0.1:${server.address().port}`;

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
    '--no-first-run'],
});
let failed = 0;
try {
  const page = await browser.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
  await page.route('**/*', (route) => (route.request().url().startsWith(base) ? route.continue() : route.abort()));
  await page.goto(`${base}/page.html`);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  for (const entry of entries) {
    const problems = [];
    let r = null;
    try {
      r = await page.evaluate((url) => window.loadOne(url), `/fixtures/${entry.file}`);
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
