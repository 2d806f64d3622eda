// MESH_ENCODING_MESHOPT (protocol.proto; the C++ reference is common/chunk/chunk_codec.h):
// the canonical bytes compressed with meshoptimizer's vertex and index codecs and zstd,
// decoded back to the canonical bytes, whose XXH3-64 the chunk's hash is then checked
// against. Input is untrusted: every size is checked before anything is allocated or
// decompressed, and the zstd frame must fill exactly the size the header announces.
import { MeshoptDecoder } from "meshoptimizer/decoder";
import { decompress } from "fzstd";
import { kMaxTriangles } from "./chunk_codec.js";

const kHeaderBytes = 56;

// The Frame_Content_Size of a zstd frame header (RFC 8878, 3.1.1.1), or -1 if the
// bytes do not start with a frame header that states it.
function zstdContentSize(f) {
  if (f.length < 6 || f[0] !== 0x28 || f[1] !== 0xb5 || f[2] !== 0x2f || f[3] !== 0xfd) return -1;
  const descriptor = f[4];
  const single = (descriptor >> 5) & 1;
  const fcsBytes = [single ? 1 : 0, 2, 4, 8][descriptor >> 6];
  const at = 5 + (single ? 0 : 1) + [0, 1, 2, 4][descriptor & 3];
  if (fcsBytes === 0 || f.length < at + fcsBytes) return -1;
  let size = 0;
  for (let i = fcsBytes - 1; i >= 0; --i) size = size * 256 + f[at + i];
  return fcsBytes === 2 ? size + 256 : size;
}

// Resolves once meshoptimizer's WebAssembly decoder is compiled.
export const meshoptReady = MeshoptDecoder.ready;

// Returns the canonical encoding (a Uint8Array) of `bytes`, or throws an Error saying
// what is malformed.
export function meshoptToCanonical(bytes) {
  if (!(bytes instanceof Uint8Array) || bytes.length < kHeaderBytes || bytes[0] !== 0x43 ||
      bytes[1] !== 0x56 || bytes[2] !== 0x4d || bytes[3] !== 0x5a) {
    throw new Error("bad meshopt chunk magic");
  }
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const V = view.getUint32(24, true), T = view.getUint32(28, true);
  if (T > kMaxTriangles || V > 3 * T) throw new Error("chunk counts out of range");
  const base = [view.getInt32(32, true), view.getInt32(36, true), view.getInt32(40, true)];
  const W = view.getUint32(44, true), A = view.getUint32(48, true), B = view.getUint32(52, true);
  if (W !== 8 && W !== 16) throw new Error("bad meshopt record size");
  // meshoptimizer's streams are never much larger than their data: cap them so that a
  // header cannot make us allocate more than a few times the decoded chunk.
  if (A > 64 + 2 * V * W || B > 64 + 24 * T) throw new Error("meshopt stream sizes out of range");
  const out = new Uint8Array(32 + 18 * V + 12 * T);
  const o = new DataView(out.buffer);
  out.set([0x43, 0x56, 0x43, 0x48]);
  out.set(bytes.subarray(4, 32), 4);
  if (V === 0 && T === 0) {
    if (bytes.length !== kHeaderBytes) throw new Error("meshopt chunk size does not match its counts");
    return out;
  }
  // The frame must announce exactly the streams' size before anything is inflated.
  const frame = bytes.subarray(kHeaderBytes);
  if (zstdContentSize(frame) !== A + 4 * V + B) throw new Error("meshopt zstd frame has the wrong size");
  let streams;
  try {
    streams = decompress(frame);
  } catch (e) {
    throw new Error(`meshopt zstd frame: ${e.message}`);
  }
  if (streams.length !== A + 4 * V + B) throw new Error("meshopt zstd frame has the wrong size");
  const records = new Uint8Array(V * W);
  const indexBytes = new Uint8Array(12 * T);
  try {
    MeshoptDecoder.decodeVertexBuffer(records, V, W, streams.subarray(0, A));
    MeshoptDecoder.decodeIndexBuffer(indexBytes, 3 * T, 4, streams.subarray(A + 4 * V));
  } catch (e) {
    throw new Error(`meshopt streams: ${e.message}`);
  }
  const rv = new DataView(records.buffer);
  const positions = new Int32Array(3 * V);
  let at = 32;
  for (let v = 0; v < V; ++v) {
    for (let a = 0; a < 3; ++a) {
      const offset = W === 8 ? rv.getUint16(v * 8 + 2 * a, true) : rv.getUint32(v * 16 + 4 * a, true);
      positions[3 * v + a] = (base[a] + offset) | 0;
      o.setInt32(at, positions[3 * v + a], true);
      at += 4;
    }
  }
  const normalsAt = at;
  at += 4 * V;
  const idOffset = W === 8 ? 6 : 12;
  for (let v = 0; v < V; ++v) out[at + v] = records[v * W + idOffset];
  at += V;
  for (let v = 0; v < V; ++v) out[at + v] = records[v * W + idOffset + 1];
  at += V;
  // Indices: each < V, each triangle rotated (winding kept) to its smallest first.
  const iv = new DataView(indexBytes.buffer);
  const tri = new Uint32Array(3 * T);
  for (let t = 0; t < T; ++t) {
    const a = iv.getUint32(12 * t, true), b = iv.getUint32(12 * t + 4, true), c = iv.getUint32(12 * t + 8, true);
    if (a >= V || b >= V || c >= V) throw new Error("chunk index out of range");
    const r = a <= b && a <= c ? [a, b, c] : b <= a && b <= c ? [b, c, a] : [c, a, b];
    tri.set(r, 3 * t);
    for (let k = 0; k < 3; ++k) o.setUint32(at + 12 * t + 4 * k, r[k], true);
  }
  // Normals: the prediction of protocol.proto, in the same double operations, plus
  // the zigzag residuals.
  const s = new Float64Array(3 * V);
  for (let t = 0; t < 3 * T; t += 3) {
    const a = 3 * tri[t], b = 3 * tri[t + 1], c = 3 * tri[t + 2];
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2];
    const wx = positions[c] - positions[a], wy = positions[c + 1] - positions[a + 1], wz = positions[c + 2] - positions[a + 2];
    const nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    const d = (nx * nx + ny * ny) + nz * nz;
    if (!(d > 0 && Number.isFinite(d))) continue;
    const k = 1 / d;
    const ex = nx * k, ey = ny * k, ez = nz * k;
    for (const i of [a, b, c]) { s[i] += ex; s[i + 1] += ey; s[i + 2] += ez; }
  }
  const residuals = new DataView(streams.buffer, streams.byteOffset + A, 4 * V);
  const q = (t) => Math.trunc(t * 32767 + (t >= 0 ? 0.5 : -0.5)) & 0xffff;
  for (let v = 0; v < V; ++v) {
    const x = s[3 * v], y = s[3 * v + 1], z = s[3 * v + 2];
    const l = (Math.abs(x) + Math.abs(y)) + Math.abs(z);
    let px = 0, py = 0;
    if (l !== 0 && Number.isFinite(l)) {
      const k = 1 / l;
      let ox = x * k, oy = y * k;
      if (z < 0) {
        const fx = (1 - Math.abs(oy)) * (ox >= 0 ? 1 : -1), fy = (1 - Math.abs(ox)) * (oy >= 0 ? 1 : -1);
        ox = fx;
        oy = fy;
      }
      px = q(ox);
      py = q(oy);
    }
    const zx = residuals.getUint16(4 * v, true), zy = residuals.getUint16(4 * v + 2, true);
    const hx = (px + ((zx >>> 1) ^ -(zx & 1))) & 0xffff, hy = (py + ((zy >>> 1) ^ -(zy & 1))) & 0xffff;
    o.setUint32(normalsAt + 4 * v, (hx | (hy << 16)) >>> 0, true);
  }
  return out;
}
