// The canonical chunk encoding (MESH_ENCODING_CANONICAL in protocol.proto; the C++
// reference is common/chunk/chunk_encoding.h), decoded from untrusted bytes.
//
// Layout, little endian: "CVCH", u32 generator version, i32 key x y z, u32 chunk size S,
// u32 vertex count V, u32 triangle count T, V x i32[3] positions (1/1024 voxel, relative
// to the chunk's origin), V x u32 octahedral normals, V x u8 copy ids, V x u8 border
// masks, T x u32[3] indices (counter-clockwise seen from the air).

// Fixed-point units per voxel (kPositionScale in common/chunk/chunk_mesh.h).
export const kPositionScale = 1024;
const kHeaderBytes = 32;
// The C++ decoder's default cap (chunk_encoding.h): no real chunk comes near it.
export const kMaxTriangles = 1 << 22;

// Returns {generatorVersion, key: {x, y, z}, chunkSize, positions: Int32Array(3V),
// normals: Uint32Array(V), copies: Uint8Array(V), border: Uint8Array(V),
// indices: Uint32Array(3T)}, or throws an Error saying what is malformed (bad magic,
// sizes that do not add up, counts above the cap, indices out of range). The arrays
// are copies: `bytes` may be reused afterwards.
export function decodeCanonical(bytes) {
  if (!(bytes instanceof Uint8Array)) throw new Error("chunk bytes are not a Uint8Array");
  if (bytes.length < kHeaderBytes || bytes[0] !== 0x43 || bytes[1] !== 0x56 ||
      bytes[2] !== 0x43 || bytes[3] !== 0x48) {
    throw new Error("bad chunk magic");
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const generatorVersion = view.getUint32(4, true);
  const key = { x: view.getInt32(8, true), y: view.getInt32(12, true), z: view.getInt32(16, true) };
  const chunkSize = view.getUint32(20, true);
  const vertices = view.getUint32(24, true);
  const triangles = view.getUint32(28, true);
  if (triangles > kMaxTriangles || vertices > 3 * triangles) throw new Error("chunk counts out of range");
  if (bytes.length - kHeaderBytes !== vertices * 18 + triangles * 12) {
    throw new Error("chunk size does not match its counts");
  }
  let at = kHeaderBytes;
  const positions = new Int32Array(3 * vertices);
  for (let i = 0; i < positions.length; ++i, at += 4) positions[i] = view.getInt32(at, true);
  const normals = new Uint32Array(vertices);
  for (let i = 0; i < vertices; ++i, at += 4) normals[i] = view.getUint32(at, true);
  const copies = bytes.slice(at, at + vertices);
  at += vertices;
  const border = bytes.slice(at, at + vertices);
  at += vertices;
  const indices = new Uint32Array(3 * triangles);
  for (let i = 0; i < indices.length; ++i, at += 4) {
    const index = view.getUint32(at, true);
    if (index >= vertices) throw new Error("chunk index out of range");
    indices[i] = index;
  }
  return { generatorVersion, key, chunkSize, positions, normals, copies, border, indices };
}

// An octahedral normal (chunk_mesh.h: int16 snorm x in the low 16 bits, y in the high;
// Cigolle et al. 2014) as a unit vector written to out[at..at+2].
export function decodeOctahedral(packed, out, at) {
  let x = ((packed << 16) >> 16) / 32767;
  let y = (packed >> 16) / 32767;
  const z = 1 - Math.abs(x) - Math.abs(y);
  if (z < 0) {
    const fx = (1 - Math.abs(y)) * (x >= 0 ? 1 : -1);
    const fy = (1 - Math.abs(x)) * (y >= 0 ? 1 : -1);
    x = fx;
    y = fy;
  }
  const length = Math.hypot(x, y, z) || 1;
  out[at] = x / length;
  out[at + 1] = y / length;
  out[at + 2] = z / length;
}
