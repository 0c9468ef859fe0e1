// Shared by the export checks: the manifest export_fixtures writes, the expected data, and
// comparisons that tolerate the documented quantisation.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

export const here = path.dirname(new URL(import.meta.url).pathname);

// Exit 77 (ctest: skipped) when the npm packages are not installed, saying how to install them.
export async function need(...modules) {
  const require = createRequire(path.join(here, 'package.json'));
  for (const m of modules) {
    try {
      require.resolve(m);
    } catch {
      console.error(`missing npm package '${m}': run scripts/setup.sh --test (npm ci in tests/js)`);
      process.exit(77);
    }
  }
}

export function manifest(dir) {
  if (!dir) {
    console.error('usage: node <script>.mjs FIXTURE_DIR');
    process.exit(2);
  }
  return JSON.parse(fs.readFileSync(path.join(dir, 'manifest.json'), 'utf8'));
}

// Written positions and normals (float32 little-endian, positions then normals). For a scene
// (entry.root, column-major 4x4), in the root's frame: what a loader places in the world.
export function expected(dir, entry) {
  const buf = fs.readFileSync(path.join(dir, entry.expected));
  const all = new Float32Array(buf.buffer, buf.byteOffset, buf.byteLength / 4);
  const n = entry.written_vertices;
  return inRoot(entry, all.subarray(0, 3 * n), all.subarray(3 * n, 6 * n));
}

// Positions and normals of a scene's meshes (data below the root) placed by entry.root.
export function inRoot(entry, positions, normals) {
  if (!entry.root) return { positions, normals };
  const m = entry.root;
  const apply = (src, translate) => {
    const out = new Float64Array(src.length);
    for (let i = 0; i < src.length; i += 3) {
      for (let r = 0; r < 3; ++r)
        out[i + r] = m[r] * src[i] + m[4 + r] * src[i + 1] + m[8 + r] * src[i + 2] + (translate ? m[12 + r] : 0);
    }
    return out;
  };
  // The root is a rotation times a uniform scale: normals turn with it (angles ignore the scale).
  return { positions: apply(positions, true), normals: apply(normals, false) };
}

export function angleDeg(a, i, b, j) {
  const ax = a[3 * i], ay = a[3 * i + 1], az = a[3 * i + 2];
  const bx = b[3 * j], by = b[3 * j + 1], bz = b[3 * j + 2];
  const c = (ax * bx + ay * by + az * bz) / (Math.hypot(ax, ay, az) * Math.hypot(bx, by, bz));
  return (Math.acos(Math.min(1, Math.max(-1, c))) * 180) / Math.PI;
}

// For each decoded vertex, the written vertex it stands for: the same index when the codec keeps
// the order, else the nearest written position (Draco's Edgebreaker renumbers vertices).
export function correspondence(written, decoded, sameOrder, cell) {
  const n = decoded.length / 3;
  const match = new Int32Array(n);
  if (sameOrder) {
    for (let i = 0; i < n; ++i) match[i] = i;
    return match;
  }
  const key = (x, y, z) => `${Math.floor(x / cell)},${Math.floor(y / cell)},${Math.floor(z / cell)}`;
  const grid = new Map();
  for (let j = 0; j < written.length / 3; ++j) {
    const k = key(written[3 * j], written[3 * j + 1], written[3 * j + 2]);
    if (!grid.has(k)) grid.set(k, []);
    grid.get(k).push(j);
  }
  for (let i = 0; i < n; ++i) {
    const x = decoded[3 * i], y = decoded[3 * i + 1], z = decoded[3 * i + 2];
    let best = Infinity, bestJ = -1;
    for (let dz = -1; dz <= 1; ++dz)
      for (let dy = -1; dy <= 1; ++dy)
        for (let dx = -1; dx <= 1; ++dx) {
          const list = grid.get(key(x + dx * cell, y + dy * cell, z + dz * cell));
          if (!list) continue;
          for (const j of list) {
            const d = Math.hypot(written[3 * j] - x, written[3 * j + 1] - y, written[3 * j + 2] - z);
            if (d < best) (best = d), (bestJ = j);
          }
        }
    match[i] = bestJ;
  }
  return match;
}

// Compares what a decoder/loader produced with what isokit wrote; returns a list of problems.
export function compare(entry, exp, positions, normals) {
  const problems = [];
  const n = positions.length / 3;
  if (n !== entry.vertices) problems.push(`${n} vertices, expected ${entry.vertices}`);
  if (normals.length !== positions.length) problems.push('NORMAL and POSITION counts differ');
  if (problems.length || n === 0) return problems;
  const cell = Math.max(entry.position_tolerance * 4, 1e-4);
  const match = correspondence(exp.positions, positions, entry.same_order, cell);
  let worstPos = 0, worstAngle = 0;
  for (let i = 0; i < n; ++i) {
    const j = match[i];
    if (j < 0) {
      problems.push(`vertex ${i} has no written vertex near it`);
      break;
    }
    worstPos = Math.max(worstPos, Math.hypot(exp.positions[3 * j] - positions[3 * i],
      exp.positions[3 * j + 1] - positions[3 * i + 1], exp.positions[3 * j + 2] - positions[3 * i + 2]));
    worstAngle = Math.max(worstAngle, angleDeg(exp.normals, j, normals, i));
  }
  if (worstPos > entry.position_tolerance)
    problems.push(`position off by ${worstPos} (tolerance ${entry.position_tolerance})`);
  if (worstAngle > entry.normal_tolerance_deg)
    problems.push(`normal off by ${worstAngle.toFixed(4)} deg (tolerance ${entry.normal_tolerance_deg})`);
  return problems;
}

// A glTF or GLB file as {json, buffers}: just enough container parsing to reach bufferView bytes.
export function loadGltf(dir, file) {
  const bytes = fs.readFileSync(path.join(dir, file));
  let json, bin = null;
  if (bytes.subarray(0, 4).toString('latin1') === 'glTF') {
    const jsonLength = bytes.readUInt32LE(12);
    json = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
    const at = 20 + jsonLength;
    if (at + 8 <= bytes.length) bin = bytes.subarray(at + 8, at + 8 + bytes.readUInt32LE(at));
  } else {
    json = JSON.parse(bytes.toString('utf8'));
  }
  const buffers = (json.buffers ?? []).map((b, i) => {
    if (b.uri === undefined) return i === 0 ? bin : null;
    if (b.uri.startsWith('data:')) return Buffer.from(b.uri.split(',')[1], 'base64');
    return fs.readFileSync(path.join(dir, decodeURIComponent(b.uri)));
  });
  const view = (i) => {
    const v = json.bufferViews[i];
    return buffers[v.buffer].subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength);
  };
  return { json, buffers, view };
}

// A localhost server for a headless-browser page: /page.html is `html`, /three/... the three.js
// package, /files/... the files of `dir`; anything else is 404. Resolves to { base, close }.
export async function servePage(html, dir) {
  const http = await import('node:http');
  const threeDir = path.join(here, 'node_modules', 'three');
  const types = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html',
    '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream' };
  const server = http.createServer((req, res) => {
    const url = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    if (url === '/page.html') {
      res.writeHead(200, { 'content-type': 'text/html' });
      return res.end(html);
    }
    let file = null;
    if (url.startsWith('/three/')) file = path.join(threeDir, url.slice('/three/'.length));
    if (url.startsWith('/files/')) file = path.join(dir, url.slice('/files/'.length));
    if (!file || file.includes('..') || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404);
      return res.end();
    }
    res.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  return { base: `http://127.0.0.1:${server.address().port}`, close: () => server.close() };
}

// Headless Chromium driven by playwright-core: Debian's chromium, or the one CHROMIUM names; exit 77
// (skipped) when there is none. `args` join the flags that keep it offline.
export async function launchChromium(args = ['--disable-gpu']) {
  await need('playwright-core');
  const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';
  if (!fs.existsSync(chromiumPath)) {
    console.error(`no Chromium at ${chromiumPath}: install the Debian package chromium (scripts/setup.sh --test)`);
    process.exit(77);
  }
  const { chromium } = await import('playwright-core');
  return chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--headless', '--no-sandbox', ...args, '--disable-background-networking', '--disable-component-update',
      '--no-first-run'],
  });
}

// A new page of `browser` at `${base}/page.html` (a servePage server), once it sets window.ready.
// It may reach only that server: any other request is aborted. `errors` collects the page's
// uncaught errors and console errors.
export async function openPage(browser, base) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  await page.route('**/*', (route) => (route.request().url().startsWith(base) ? route.continue() : route.abort()));
  await page.goto(`${base}/page.html`);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 30000 });
  return { page, errors };
}
