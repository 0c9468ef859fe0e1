// Compares isokit's MikkTSpace tangents with the reference implementation (npm `mikktspace`, a
// WebAssembly build of it), called as three.js calls it for glTF: de-indexed triangles, then
// w negated for glTF's texture convention. Input: the directory tangent_fixtures wrote.
// Passes when, on every mesh, >= 99.9 % of corners are within 0.1 deg and every w agrees.
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { need, here } from './common.mjs';

await need('mikktspace');
const require = createRequire(path.join(here, 'package.json'));
const { generateTangents } = require('mikktspace');

const dir = process.argv[2];
if (!dir) {
  console.error('usage: node mikktspace_compare.mjs FIXTURE_DIR');
  process.exit(2);
}
let failed = false;
for (const name of JSON.parse(fs.readFileSync(path.join(dir, 'manifest.json'), 'utf8'))) {
  const buf = fs.readFileSync(path.join(dir, `${name}.bin`));
  const n = buf.readUInt32LE(0);
  const all = new Float32Array(buf.buffer.slice(buf.byteOffset + 4, buf.byteOffset + buf.byteLength));
  const positions = all.slice(0, 3 * n), normals = all.slice(3 * n, 6 * n), uvs = all.slice(6 * n, 8 * n);
  const ours = all.subarray(8 * n, 12 * n);
  const ref = generateTangents(positions, normals, uvs);
  let within = 0, wrongW = 0, worst = 0;
  for (let c = 0; c < n; ++c) {
    const a = ours.subarray(4 * c, 4 * c + 3), b = ref.subarray(4 * c, 4 * c + 3);
    const cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
    const angle = Math.atan2(Math.hypot(cx, cy, cz), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * 180 / Math.PI;
    if (angle <= 0.1) ++within;
    if (!(angle <= worst)) worst = angle;
    if (ours[4 * c + 3] !== -ref[4 * c + 3]) ++wrongW;
  }
  const fraction = within / n;
  const ok = n > 0 && fraction >= 0.999 && wrongW === 0;
  failed ||= !ok;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}: ${n} corners, ${(100 * fraction).toFixed(3)} % within 0.1 deg, ` +
    `max ${worst.toExponential(2)} deg, ${wrongW} w differ`);
}
process.exit(failed ? 1 : 0);
