// three.js as a real client of normal-mapped glTF (it uses the file's TANGENT, unlike Blender):
// loads fine.glb (isokit extract) and coarse_map.glb (isokit bake) from DIR in headless Chromium
// (WebGL through SwiftShader), renders each with MeshNormalMaterial (the per-pixel shading normal
// after the normal map) into a float target under one camera (512 x 512: the map's mipmaps then
// blur little): the baked file as it is, with its map turned off in the client (the coarse mesh's
// vertex normals alone) and with its green channel flipped in the client (normalScale.y = -1), and
// measures the per-pixel angle to the fine mesh over pixels covered by both. Fails unless the file carries uv, tangents and the map, coarse + map at least halves the
// mean angle of coarse without it, and flipped green is worse. Prints one JSON line of figures.
import fs from 'node:fs';
import { need, servePage } from './common.mjs';

await need('three', 'playwright-core');
const { chromium } = await import('playwright-core');

const dir = process.argv[2];
const size = Number(process.argv[3] ?? 512);
if (!dir) {
  console.error('usage: node normal_map_three.mjs DIR [SIZE]');
  process.exit(2);
}
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.error(`no Chromium at ${chromiumPath}: install the Debian package chromium (scripts/setup.sh --test)`);
  process.exit(77);
}

const pageHtml = `<!doctype html><html><head><meta charset="utf-8"><title>isokit normal map check</title>
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
</head><body><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
const size = ${size};
const renderer = new THREE.WebGLRenderer({ antialias: false, alpha: true });
renderer.setSize(size, size);
const target = new THREE.WebGLRenderTarget(size, size, { type: THREE.FloatType });
const loader = new GLTFLoader();
let camera = null, fine = null;
window.shade = async (url, mode) => {
  const gltf = await loader.loadAsync(url);
  const scene = gltf.scene;
  scene.updateMatrixWorld(true);
  const info = { meshes: 0, tangents: false, uvs: false, normalMap: null };
  scene.traverse((o) => {
    if (!o.isMesh) return;
    ++info.meshes;
    info.tangents ||= !!o.geometry.attributes.tangent;
    info.uvs ||= !!o.geometry.attributes.uv;
    const m = o.material;
    if (m.normalMap) info.normalMap = { width: m.normalMap.image.width, height: m.normalMap.image.height };
    const map = mode === 'no map' ? null : m.normalMap ?? null;
    const material = new THREE.MeshNormalMaterial({ normalMap: map });
    if (map) material.normalScale.set(m.normalScale.x, mode === 'flip green' ? -m.normalScale.y : m.normalScale.y);
    o.material = material;
  });
  if (!camera) {  // fitted to the first file (the fine mesh), then kept
    const sphere = new THREE.Box3().setFromObject(scene).getBoundingSphere(new THREE.Sphere());
    camera = new THREE.PerspectiveCamera(40, 1, sphere.radius / 100, sphere.radius * 10);
    const az = 30 * Math.PI / 180, el = 35 * Math.PI / 180;
    const d = sphere.radius / Math.sin(20 * Math.PI / 180);
    camera.position.set(Math.cos(el) * Math.cos(az), Math.sin(el), Math.cos(el) * Math.sin(az)).multiplyScalar(d).add(sphere.center);
    camera.lookAt(sphere.center);
  }
  renderer.setRenderTarget(target);
  renderer.setClearColor(0x000000, 0);
  renderer.clear();
  renderer.render(scene, camera);
  const pixels = new Float32Array(size * size * 4);
  renderer.readRenderTargetPixels(target, 0, 0, size, size, pixels);
  renderer.setRenderTarget(null);
  if (!fine) {
    fine = pixels;
    return info;
  }
  // MeshNormalMaterial writes 0.5 + 0.5 n (view space); alpha 1 where the mesh covers the pixel.
  const angles = [];
  for (let i = 0; i < size * size; ++i) {
    if (!(fine[4 * i + 3] > 0.5 && pixels[4 * i + 3] > 0.5)) continue;
    let dot = 0, la = 0, lb = 0;
    for (let c = 0; c < 3; ++c) {
      const a = 2 * fine[4 * i + c] - 1, b = 2 * pixels[4 * i + c] - 1;
      dot += a * b; la += a * a; lb += b * b;
    }
    angles.push(Math.acos(Math.min(1, Math.max(-1, dot / Math.sqrt(la * lb)))) * 180 / Math.PI);
  }
  angles.sort((x, y) => x - y);
  info.error = { pixels: angles.length, mean: angles.reduce((s, x) => s + x, 0) / Math.max(1, angles.length),
    p95: angles[Math.floor(0.95 * (angles.length - 1))] ?? null };
  return info;
};
window.ready = true;
</script></body></html>`;

const server = await servePage(pageHtml, dir);
const base = server.base;

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const problems = [];
const result = { size };
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => problems.push(`page error: ${e}`));
  await page.route('**/*', (route) => (route.request().url().startsWith(base) ? route.continue() : route.abort()));
  await page.goto(`${base}/page.html`);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  const shade = (file, mode = '') => page.evaluate(([u, f]) => window.shade(u, f), [`/files/${file}`, mode]);
  await shade('fine.glb');
  const passes = { coarse: await shade('coarse_map.glb', 'no map'), coarse_map: await shade('coarse_map.glb'),
    coarse_map_flipped_green: await shade('coarse_map.glb', 'flip green') };
  const map = passes.coarse_map;
  if (!map.tangents) problems.push('coarse_map.glb: three.js made no tangent attribute');
  if (!map.uvs) problems.push('coarse_map.glb: three.js made no uv attribute');
  if (!map.normalMap || !(map.normalMap.width > 0)) problems.push('coarse_map.glb: no normal map loaded');
  result.normal_map = map.normalMap;
  for (const [name, pass] of Object.entries(passes)) result[name] = pass.error;
  if (!(result.coarse.pixels > size * size / 20)) problems.push(`only ${result.coarse.pixels} pixels covered`);
  if (!(result.coarse_map.mean <= 0.5 * result.coarse.mean))
    problems.push(`coarse + map ${result.coarse_map.mean.toFixed(2)} deg does not halve coarse ${result.coarse.mean.toFixed(2)} deg`);
  if (!(result.coarse_map_flipped_green.mean > result.coarse_map.mean))
    problems.push('flipping the green channel does not make it worse');
} finally {
  await browser.close();
  server.close();
}
console.log(`ISOKIT_RESULT ${JSON.stringify(result)}`);
if (problems.length) {
  console.log(`FAIL\n  ${problems.join('\n  ')}`);
  process.exit(1);
}
console.log('ok');
