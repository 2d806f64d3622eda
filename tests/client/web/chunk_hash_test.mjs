// The page's XXH3-64 (hash-wasm) against the server's (xxHash's XXH3_64bits): every
// chunk of a real region hashes to the value the server sent, and a flipped byte does
// not.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { chunkHash, initChunkHash } from "../../../client/web/src/chunk_hash.js";
import { decodeCanonical } from "../../../client/web/src/chunk_codec.js";
import { protocol, fetchAroundSpawn, startServer } from "./test_support.mjs";
import { hashOf } from "../../../client/web/src/protocol_types.js";

let server;
before(async () => { server = await startServer(); await initChunkHash(); });
after(async () => { await server?.stop(); });

test("every streamed chunk's hash equals the page's XXH3-64 of its bytes", async () => {
  const { chunks, complete } = await fetchAroundSpawn(server.port, 24);
  assert.ok(chunks.length >= 8, `only ${chunks.length} chunks`);
  assert.equal(complete.chunks_sent, chunks.length);
  let nonEmpty = 0;
  for (const chunk of chunks) {
    assert.equal(chunk.encoding, protocol.MeshEncoding.MESH_ENCODING_CANONICAL);
    assert.equal(chunkHash(chunk.mesh), hashOf(chunk.hash), `chunk ${JSON.stringify(chunk.key)}`);
    const mesh = decodeCanonical(chunk.mesh);
    assert.deepEqual(mesh.key, { x: chunk.key.x, y: chunk.key.y, z: chunk.key.z });
    if (mesh.indices.length) ++nonEmpty;
  }
  assert.ok(nonEmpty >= 4, `only ${nonEmpty} chunks with a surface`);
  const bytes = chunks.find((c) => c.mesh.length > 1000).mesh.slice();
  const before = chunkHash(bytes);
  bytes[bytes.length - 7] ^= 0x01;
  assert.notEqual(chunkHash(bytes), before);
});
