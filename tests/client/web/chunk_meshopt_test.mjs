// The page's decoder of MESH_ENCODING_MESHOPT (meshoptimizer's JavaScript decoder and
// fzstd) against the server's encoder: every chunk of a real region decodes to bytes
// whose XXH3-64 is the chunk's hash (the canonical bytes, bit for bit), and damaged or
// lying inputs are refused.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { decodeCanonical } from "../../../client/web/src/chunk_codec.js";
import { chunkHash, initChunkHash } from "../../../client/web/src/chunk_hash.js";
import { meshoptReady, meshoptToCanonical } from "../../../client/web/src/chunk_meshopt.js";
import { hashOf } from "../../../client/web/src/protocol_types.js";
import { fetchAroundSpawn, protocol, startServer } from "./test_support.mjs";

const MESHOPT = protocol.MeshEncoding.MESH_ENCODING_MESHOPT;
let server, chunks;
before(async () => {
  server = await startServer();
  await initChunkHash();
  await meshoptReady;
  const got = await fetchAroundSpawn(server.port, 24, [MESHOPT]);
  assert.deepEqual(got.world.encodings.includes(MESHOPT), true, "the server offers meshopt");
  chunks = got.chunks;
});
after(async () => { await server?.stop(); });

test("every meshopt chunk decodes to its canonical bytes", () => {
  let surfaces = 0, wire = 0, raw = 0;
  for (const c of chunks) {
    assert.equal(c.encoding, MESHOPT);
    const canonical = meshoptToCanonical(c.mesh);
    assert.equal(chunkHash(canonical), hashOf(c.hash), `chunk ${JSON.stringify(c.key)}`);
    const mesh = decodeCanonical(canonical);
    if (mesh.indices.length) ++surfaces;
    wire += c.mesh.length;
    raw += canonical.length;
  }
  assert.ok(surfaces >= 4, `only ${surfaces} chunks with a surface`);
  assert.ok(wire < raw / 2, `meshopt ${wire} bytes for ${raw} canonical`);
  console.log(`meshopt: ${chunks.length} chunks, ${wire} bytes on the wire for ${raw} canonical`);
});

test("damaged meshopt chunks are refused or fail their hash", () => {
  const c = chunks.find((x) => x.mesh.length > 400);
  const bytes = Uint8Array.from(c.mesh);
  const bad = (mutate) => { const b = bytes.slice(); mutate(b, new DataView(b.buffer)); return b; };
  assert.throws(() => meshoptToCanonical(bad((b) => { b[3] = 0x41; })), /magic/);
  assert.throws(() => meshoptToCanonical(bytes.slice(0, 40)), /magic/);
  assert.throws(() => meshoptToCanonical(bad((b, v) => v.setUint32(28, 0xffffffff, true))), /counts out of range/);
  assert.throws(() => meshoptToCanonical(bad((b, v) => v.setUint32(44, 12, true))), /record size/);
  assert.throws(() => meshoptToCanonical(bad((b, v) => v.setUint32(48, 0x7fffffff, true))), /stream sizes/);
  // A stream size that no longer adds up to the zstd frame's content.
  assert.throws(() => meshoptToCanonical(bad((b, v) => v.setUint32(52, v.getUint32(52, true) + 4, true))), /zstd|wrong size/);
  assert.throws(() => meshoptToCanonical(bytes.slice(0, bytes.length - 9)), /zstd|wrong size/);
  // A flipped byte in the compressed data: refused, or decoded to bytes that fail the
  // hash, or (a byte the output does not depend on, e.g. zstd's checksum, which fzstd
  // does not read) decoded to the very same canonical bytes.
  const original = meshoptToCanonical(bytes);
  let caught = 0, hashed = 0, same = 0;
  for (let at = 60; at < bytes.length; at += Math.max(1, Math.floor(bytes.length / 40))) {
    const b = bytes.slice();
    b[at] ^= 0x10;
    let decoded;
    try {
      decoded = meshoptToCanonical(b);
    } catch {
      ++caught;
      continue;
    }
    if (Buffer.from(decoded).equals(Buffer.from(original))) ++same;
    else { assert.notEqual(chunkHash(decoded), hashOf(c.hash)); ++hashed; }
  }
  assert.ok(caught + hashed > 0);
  console.log(`meshopt: of the damaged chunks ${caught} refused, ${hashed} failed the hash, ` +
              `${same} decoded unchanged`);
});
