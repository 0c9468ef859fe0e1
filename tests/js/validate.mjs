// Every file isokit writes must pass the Khronos glTF-Validator with zero errors, warnings and
// infos (hints are printed, not failed).
import fs from 'node:fs';
import path from 'node:path';
import { need, manifest } from './common.mjs';

await need('gltf-validator');
const validator = (await import('gltf-validator')).default;

const dir = process.argv[2];
let failed = 0;
for (const entry of manifest(dir)) {
  const file = path.join(dir, entry.file);
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: entry.file,
    maxIssues: 100,
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(uri))))),
  });
  const i = report.issues;
  // Infos fail too, except the two the validator reports for the compression extensions it cannot
  // decode: the extension itself, and the buffers / bufferViews only that extension uses.
  const excused = (m) => entry.compression !== 'none' && m.severity === 2 &&
    (m.code === 'UNSUPPORTED_EXTENSION' || (m.code === 'UNUSED_OBJECT' && /^\/buffer(View)?s\/\d+$/.test(m.pointer)));
  const infos = i.messages.filter((m) => m.severity === 2 && !excused(m)).length;
  const ok = i.numErrors === 0 && i.numWarnings === 0 && infos === 0;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${entry.file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ` +
    `${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages) console.log(`       ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  if (!ok) ++failed;
}
if (failed) {
  console.error(`${failed} file(s) with validator errors, warnings or infos`);
  process.exit(1);
}
