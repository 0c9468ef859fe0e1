// Decodes every Draco file isokit writes with Google's own decoder (npm draco3d, the same code the
// Draco project ships for the web) and compares vertex count, triangle count, positions and normals
// with what isokit wrote.
import { need, manifest, expected, loadGltf, compare, inRoot } from './common.mjs';

await need('draco3d');
const draco3d = (await import('draco3d')).default;
const draco = await draco3d.createDecoderModule({});

function decode(bytes, ids) {
  const decoder = new draco.Decoder();
  const buffer = new draco.DecoderBuffer();
  buffer.Init(new Int8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength), bytes.byteLength);
  if (decoder.GetEncodedGeometryType(buffer) !== draco.TRIANGULAR_MESH) throw new Error('not a Draco triangle mesh');
  const mesh = new draco.Mesh();
  const status = decoder.DecodeBufferToMesh(buffer, mesh);
  if (!status.ok()) throw new Error(`Draco: ${status.error_msg()}`);
  const read = (id) => {
    const attribute = decoder.GetAttributeByUniqueId(mesh, id);
    const values = new draco.DracoFloat32Array();
    decoder.GetAttributeFloatForAllPoints(mesh, attribute, values);
    const out = new Float32Array(values.size());
    for (let k = 0; k < out.length; ++k) out[k] = values.GetValue(k);
    draco.destroy(values);
    return out;
  };
  const result = { positions: read(ids.POSITION), normals: read(ids.NORMAL), triangles: mesh.num_faces() };
  [mesh, buffer, decoder].forEach((o) => draco.destroy(o));
  return result;
}

const dir = process.argv[2];
let failed = 0, checked = 0;
for (const entry of manifest(dir)) {
  if (entry.compression !== 'draco') continue;
  ++checked;
  const { json, view } = loadGltf(dir, entry.file);
  const problems = [];
  if (!json.extensionsRequired?.includes('KHR_draco_mesh_compression')) problems.push('not in extensionsRequired');
  // Every primitive of every mesh, in node order (isokit's meshes hang below the root in order).
  const positions = [], normals = [];
  let triangles = 0;
  for (const mesh of json.meshes) {
    for (const prim of mesh.primitives) {
      const ext = prim.extensions.KHR_draco_mesh_compression;
      const d = decode(view(ext.bufferView), ext.attributes);
      const count = json.accessors[prim.attributes.POSITION].count;
      if (d.positions.length / 3 !== count) problems.push(`decoded ${d.positions.length / 3} vertices, accessor says ${count}`);
      if (d.triangles * 3 !== json.accessors[prim.indices].count) problems.push('decoded triangle count differs from the indices accessor');
      for (const x of d.positions) positions.push(x);
      for (const x of d.normals) normals.push(x);
      triangles += d.triangles;
    }
  }
  if (triangles !== entry.triangles) problems.push(`${triangles} triangles, expected ${entry.triangles}`);
  const placed = inRoot(entry, Float32Array.from(positions), Float32Array.from(normals));
  problems.push(...compare(entry, expected(dir, entry), placed.positions, placed.normals));
  const d = { positions, triangles };
  console.log(`${problems.length ? 'FAIL' : 'ok  '} ${entry.file}: ${d.positions.length / 3} vertices, ${d.triangles} triangles` +
    (problems.length ? `\n       ${problems.join('\n       ')}` : ''));
  if (problems.length) ++failed;
}
if (checked === 0) {
  console.error('no Draco files in the manifest');
  process.exit(1);
}
if (failed) process.exit(1);
