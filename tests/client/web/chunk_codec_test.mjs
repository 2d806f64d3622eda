// The page's decoder of the canonical chunk encoding: a hand-built chunk decodes to its
// fields, and malformed bytes (bad magic, wrong sizes, counts or indices out of range)
// are refused with the reason, never half-decoded.
import assert from "node:assert/strict";
import { test } from "node:test";
import { decodeCanonical, decodeOctahedral } from "../../../client/web/src/chunk_codec.js";

// The encoding of chunk_encoding.h, written independently of the decoder.
function encode({ version = 2, key = [1, -2, 3], size = 32, positions, normals, copies, border, indices }) {
  const V = normals.length, T = indices.length / 3;
  const bytes = new Uint8Array(32 + V * 18 + T * 12);
  const view = new DataView(bytes.buffer);
  bytes.set([0x43, 0x56, 0x43, 0x48]);
  [version, ...key, size, V, T].forEach((v, i) => view.setUint32(4 + 4 * i, v >>> 0, true));
  let at = 32;
  for (const p of positions) { view.setInt32(at, p, true); at += 4; }
  for (const n of normals) { view.setUint32(at, n, true); at += 4; }
  for (const c of copies) bytes[at++] = c;
  for (const b of border) bytes[at++] = b;
  for (const i of indices) { view.setUint32(at, i, true); at += 4; }
  return bytes;
}

const up = (0x7fff << 16) >>> 0;  // octahedral (0, 1, 0): x = 0, y = 32767
const triangle = {
  positions: [0, 0, 0, 1024, -5, 0, 0, 2048, 32 * 1024],
  normals: [up, up, 0],
  copies: [0, 1, 0],
  border: [0b000001, 0, 0b100000],
  indices: [0, 1, 2],
};

test("a chunk decodes to its fields", () => {
  const m = decodeCanonical(encode(triangle));
  assert.equal(m.generatorVersion, 2);
  assert.deepEqual(m.key, { x: 1, y: -2, z: 3 });
  assert.equal(m.chunkSize, 32);
  assert.deepEqual([...m.positions], triangle.positions);
  assert.deepEqual([...m.normals], triangle.normals);
  assert.deepEqual([...m.copies], triangle.copies);
  assert.deepEqual([...m.border], triangle.border);
  assert.deepEqual([...m.indices], triangle.indices);
});

test("an empty chunk (header only, 32 bytes) decodes", () => {
  const m = decodeCanonical(encode({ positions: [], normals: [], copies: [], border: [], indices: [] }));
  assert.equal(m.positions.length, 0);
  assert.equal(m.indices.length, 0);
});

test("malformed chunks are refused with the reason", () => {
  const good = encode(triangle);
  const badMagic = good.slice(); badMagic[0] = 0x44;
  assert.throws(() => decodeCanonical(badMagic), /bad chunk magic/);
  assert.throws(() => decodeCanonical(good.slice(0, 20)), /bad chunk magic/);
  assert.throws(() => decodeCanonical(good.slice(0, good.length - 1)), /does not match its counts/);
  const longer = new Uint8Array(good.length + 1); longer.set(good);
  assert.throws(() => decodeCanonical(longer), /does not match its counts/);
  assert.throws(() => decodeCanonical(encode({ ...triangle, indices: [0, 1, 3] })), /index out of range/);
  // More vertices than three per triangle, and a triangle count over the cap.
  const many = encode(triangle); new DataView(many.buffer).setUint32(24, 4, true);
  assert.throws(() => decodeCanonical(many), /counts out of range/);
  const huge = encode(triangle); new DataView(huge.buffer).setUint32(28, 0xffffffff, true);
  assert.throws(() => decodeCanonical(huge), /counts out of range/);
  assert.throws(() => decodeCanonical([1, 2, 3]), /not a Uint8Array/);
});

test("octahedral normals decode to unit vectors, folded below z = 0", () => {
  const out = new Float32Array(3);
  decodeOctahedral(up, out, 0);
  assert.deepEqual([...out].map((v) => Math.round(v * 1e4) / 1e4), [0, 1, 0]);
  decodeOctahedral(0, out, 0);  // (0, 0) -> +z
  assert.deepEqual([...out], [0, 0, 1]);
  // (x, y) = (1, 0) lies on the fold: -z would need x = 1 - |y| = 1, so x encodes +x.
  decodeOctahedral(0x7fff, out, 0);
  assert.ok(Math.abs(out[0] - 1) < 1e-4 && Math.abs(out[2]) < 1e-4);
  // (0.5, 0.75) is past the fold (|x| + |y| > 1): z < 0.
  decodeOctahedral((Math.round(0.5 * 32767) | (Math.round(0.75 * 32767) << 16)) >>> 0, out, 0);
  assert.ok(out[2] < 0);
  assert.ok(Math.abs(Math.hypot(...out) - 1) < 1e-6);
});
