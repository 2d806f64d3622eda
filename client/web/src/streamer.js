// Which chunks the page holds and asks for: a sphere around the camera, re-requested
// as the camera moves with the held chunks listed (the server skips those whose hash
// still matches), far chunks unloaded. Every chunk is checked before it is shown: its
// encoding decoded (meshopt to canonical bytes first) with every size and index
// checked, its hash against XXH3-64 of the canonical bytes, its key against the key in
// its bytes.
//
// Status (the `status` object, exposed as window.caveStatus) counts what happened;
// nothing here throws on bad server data: it is counted, reported through onProblem,
// and the chunk is dropped.
import { decodeCanonical, decodeOctahedral } from "./chunk_codec.js";
import { chunkHash } from "./chunk_hash.js";
import { meshoptToCanonical } from "./chunk_meshopt.js";
import { hashOf, longOf } from "./protocol_types.js";
import { WeldIndex } from "./weld.js";

const nameOf = (k) => `${k.x},${k.y},${k.z}`;

export class Streamer {
  // `sink`: {addChunk(name, mesh, normals), removeChunk(name)} (the scene).
  // `onProblem(text, sticky)`: something to show in the banner.
  constructor(protocol, connection, sink, status, onProblem, options) {
    this.protocol = protocol;
    this.connection = connection;
    this.sink = sink;
    this.status = status;
    this.onProblem = onProblem;
    this.radius = options.radius;
    this.chunks = new Map();   // name -> {key, hash (BigInt), triangles, centre [x, y, z]}
    this.weld = new WeldIndex();
    this.world = null;
    this.requests = new Map(); // id -> {sentAt, centre, spawn}
    this.nextId = 1;
    this.lastCentre = null;
    this.retryAt = 0;
  }

  // A (re)connection reached WorldInfo. A different world (seed, generator, sizes)
  // drops what is held.
  onWorld(world) {
    const same = this.world && this.world.seed.toString() === world.seed.toString() &&
      this.world.generator_version === world.generator_version &&
      this.world.voxel_size === world.voxel_size && this.world.chunk_size === world.chunk_size;
    if (!same) for (const name of [...this.chunks.keys()]) this.#unload(name);
    this.world = world;
    this.chunkMetres = world.chunk_size * world.voxel_size;
    this.maxChunks = world.limits?.max_chunks_per_request || 4096;
    this.requests.clear();
    this.lastCentre = null;
    this.retryAt = 0;
    this.status.world = { name: world.world_name, seed: world.seed.toString(), generator: world.generator_version,
                          spawn: [world.spawn.x, world.spawn.y, world.spawn.z] };
  }

  // Called every frame with the camera position (metres): asks for the sphere around
  // it when it moved more than a quarter of the radius since the last request (the
  // open one is cancelled), and unloads chunks beyond the radius plus a margin.
  update(position) {
    if (!this.world || !this.connection.open || performance.now() < this.retryAt) return;
    const moved = this.lastCentre ? Math.hypot(position[0] - this.lastCentre[0], position[1] - this.lastCentre[1],
                                               position[2] - this.lastCentre[2]) : Infinity;
    if (moved < this.radius / 4) return;
    for (const id of this.requests.keys()) this.connection.send({ cancel: { request_id: id } });
    this.#request(position);
    const keep = this.radius + 2 * this.chunkMetres;
    for (const [name, chunk] of this.chunks) {
      if (this.#distance(chunk, position) > keep) this.#unload(name);
    }
  }

  onMessage(m) {
    if (m.chunk) this.#onChunk(m.chunk);
    else if (m.complete) this.#onComplete(m.complete);
    else if (m.error) this.#onError(m.error);
  }

  #request(centre) {
    const id = this.nextId++;
    const held = [];
    for (const chunk of this.chunks.values()) {
      if (held.length >= this.maxChunks) break;
      if (this.#distance(chunk, centre) <= this.radius) held.push({ key: chunk.key, hash: longOf(chunk.hash) });
    }
    const spawn = this.lastCentre === null && this.status.spawnCompleteMs === null;
    const sphere = { centre: { x: centre[0], y: centre[1], z: centre[2] }, radius: this.radius };
    if (!this.connection.send({ region: { request_id: id, sphere, focus: sphere.centre, held } })) return;
    this.requests.set(id, { sentAt: performance.now(), spawn });
    this.lastCentre = [...centre];
    ++this.status.requestsSent;
  }

  // Distance from a point to the chunk's box, metres.
  #distance(chunk, p) {
    const s = this.chunkMetres;
    let d2 = 0;
    for (const [a, k] of [[0, chunk.key.x], [1, chunk.key.y], [2, chunk.key.z]]) {
      const lo = k * s, hi = lo + s;
      const d = p[a] < lo ? lo - p[a] : p[a] > hi ? p[a] - hi : 0;
      d2 += d * d;
    }
    return Math.sqrt(d2);
  }

  #onChunk(c) {
    const st = this.status;
    ++st.chunksReceived;
    const where = `chunk (${c.key?.x}, ${c.key?.y}, ${c.key?.z})`;
    const E = this.protocol.MeshEncoding;
    let canonical = c.mesh;
    if (c.encoding === E.MESH_ENCODING_MESHOPT) {
      try {
        canonical = meshoptToCanonical(c.mesh);
      } catch (e) {
        ++st.decodeErrors;
        return this.onProblem(`${where}: ${e.message}; chunk dropped`, true);
      }
      ++st.chunksMeshopt;
    } else if (c.encoding !== E.MESH_ENCODING_CANONICAL) {
      ++st.decodeErrors;
      return this.onProblem(`${where}: unknown mesh encoding ${c.encoding}; chunk dropped`, true);
    }
    st.meshBytes += c.mesh.length;
    st.canonicalBytes += canonical.length;
    const expected = hashOf(c.hash);
    const actual = chunkHash(canonical);
    if (actual !== expected) {
      ++st.hashMismatches;
      return this.onProblem(`${where}: hash mismatch (sent ${expected.toString(16)}, bytes hash to ` +
                            `${actual.toString(16)}); chunk dropped`, true);
    }
    ++st.chunksHashChecked;
    let mesh;
    try {
      mesh = decodeCanonical(canonical);
      if (mesh.key.x !== c.key.x || mesh.key.y !== c.key.y || mesh.key.z !== c.key.z) throw new Error("key differs from the chunk's");
      if (mesh.chunkSize !== this.world.chunk_size) throw new Error("chunk size differs from the world's");
    } catch (e) {
      ++st.decodeErrors;
      return this.onProblem(`${where}: ${e.message}; chunk dropped`, true);
    }
    const name = nameOf(mesh.key);
    if (this.chunks.has(name)) this.#unload(name);
    const normals = new Float32Array(3 * mesh.normals.length);
    for (let i = 0; i < mesh.normals.length; ++i) decodeOctahedral(mesh.normals[i], normals, 3 * i);
    this.weld.add(mesh, normals);
    const triangles = mesh.indices.length / 3;
    this.chunks.set(name, { key: mesh.key, hash: expected, triangles });
    st.triangles += triangles;
    if (triangles > 0) this.sink.addChunk(name, mesh, normals, this.world.voxel_size);
    this.#publish();
  }

  #onComplete(done) {
    const request = this.requests.get(done.request_id);
    if (!request) return;
    this.requests.delete(done.request_id);
    const st = this.status;
    st.lastRegionLatencyMs = Math.round(performance.now() - request.sentAt);
    st.chunksSkipped += done.chunks_skipped;
    if (!done.cancelled) {
      ++st.regionsCompleted;
      if (request.spawn && st.spawnCompleteMs === null) st.spawnCompleteMs = Math.round(performance.now());
    }
  }

  #onError(e) {
    const st = this.status;
    const name = this.protocol.errorName(e.code);
    st.errors.push({ code: name, message: e.message, requestId: e.request_id });
    if (e.scope === this.protocol.ErrorScope.ERROR_SCOPE_REQUEST) {
      this.requests.delete(e.request_id);
      // A refused request (e.g. SHUTTING_DOWN) is asked again a second later.
      this.lastCentre = null;
      this.retryAt = performance.now() + 1000;
    }
    this.onProblem(`server error ${name}${e.request_id ? ` (request ${e.request_id})` : ""}: ${e.message}`, false);
  }

  #unload(name) {
    const chunk = this.chunks.get(name);
    if (!chunk) return;
    this.status.triangles -= chunk.triangles;
    this.chunks.delete(name);
    this.weld.remove(chunk.key);
    this.sink.removeChunk(name);
    this.#publish();
  }

  #publish() {
    const st = this.status;
    st.chunksHeld = this.chunks.size;
    st.chunksWelded = this.weld.totals.welded;
    st.weldedEdges = this.weld.totals.matchedEdges;
    st.cracks = this.weld.totals.cracks;
  }
}
