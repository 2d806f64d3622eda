// XXH3-64 (seed 0) of a chunk's canonical bytes, the hash Chunk.hash carries (the
// server takes it with xxHash's XXH3_64bits). hash-wasm's WebAssembly build is bundled
// inline, so the page fetches nothing for it.
import { createXXHash3 } from "hash-wasm";

let hasher = null;

// Resolves once the WebAssembly module is compiled; call before chunkHash.
export async function initChunkHash() {
  if (!hasher) hasher = await createXXHash3(0, 0);
}

// The hash of `bytes` as an unsigned BigInt. Synchronous after initChunkHash.
export function chunkHash(bytes) {
  if (!hasher) throw new Error("initChunkHash() first");
  hasher.init();
  hasher.update(bytes);
  return BigInt("0x" + hasher.digest("hex"));
}
