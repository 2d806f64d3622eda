// The server's weld rule in the page (common/chunk/chunk_weld.h, protocol.proto): the
// vertices of different chunks are one vertex exactly when their world fixed-point
// positions (key * S * 1024 + q) and copy ids are equal.
//
// A chunk's surface is closed except where it meets the chunk's faces; there it has
// open edges (used by one of its triangles only). A seam is welded when each such edge
// A->B finds its twin B->A among the open edges of the chunks across the face: that is
// the check of ValidateRegion (chunk_weld.h) done incrementally, as chunks come and go.
// An open edge with no twin is a crack once every chunk that could hold the twin is
// here (the chunks across the faces the edge lies on, its endpoints' common border
// bits), and "outer" (pending) while one of them is missing.
//
// WeldIndex also gives the welded normal: a vertex shared by chunks takes the normal of
// the first chunk that brought it (as WeldChunks does), so lighting has no seams.
//
// Not thread-safe (the page is single-threaded).

const chunkName = (x, y, z) => `${x},${y},${z}`;

// The offsets of the chunks that share a point with `mask`'s border bits (bit 2a: low
// face of axis a, bit 2a + 1: high face), excluding (0, 0, 0).
function neighbourOffsets(mask) {
  const options = [0, 1, 2].map((a) => [0, ...((mask >> (2 * a)) & 1 ? [-1] : []),
                                        ...((mask >> (2 * a + 1)) & 1 ? [1] : [])]);
  const out = [];
  for (const dx of options[0]) for (const dy of options[1]) for (const dz of options[2]) {
    if (dx || dy || dz) out.push([dx, dy, dz]);
  }
  return out;
}

export class WeldIndex {
  constructor() {
    this.chunks = new Map();    // name -> {key, openEdges: [{from, to, mask}], vertexKeys, state}
    this.openEdges = new Map(); // "A>B" -> number of chunks with this open edge
    this.normals = new Map();   // border vertex key -> {normal: [x, y, z], users}
    this.totals = { welded: 0, cracks: 0, matchedEdges: 0, duplicateEdges: 0 };
  }

  has(key) { return this.chunks.has(chunkName(key.x, key.y, key.z)); }

  // Adds a decoded chunk (chunk_codec.js) whose float normals are `normals` (3 per
  // vertex); rewrites the normals of vertices it shares with chunks already held to
  // theirs. A key already held is replaced.
  add(mesh, normals) {
    const name = chunkName(mesh.key.x, mesh.key.y, mesh.key.z);
    if (this.chunks.has(name)) this.remove(mesh.key);
    const S = mesh.chunkSize * 1024;
    const ox = mesh.key.x * S, oy = mesh.key.y * S, oz = mesh.key.z * S;
    const p = mesh.positions;
    const vertexKey = (v) => `${ox + p[3 * v]},${oy + p[3 * v + 1]},${oz + p[3 * v + 2]},${mesh.copies[v]}`;
    const vertexKeys = new Map();  // border vertex index -> key
    for (let v = 0; v < mesh.border.length; ++v) {
      if (!mesh.border[v]) continue;
      const k = vertexKey(v);
      vertexKeys.set(v, k);
      const shared = this.normals.get(k);
      if (shared) {
        ++shared.users;
        normals.set(shared.normal, 3 * v);
      } else {
        this.normals.set(k, { normal: normals.slice(3 * v, 3 * v + 3), users: 1 });
      }
    }
    // Open edges: directed edges whose reverse is not in the chunk. Only edges between
    // border vertices can be open in a valid chunk; others would be holes, left for the
    // server's validator (they would show here as cracks: no chunk can hold their twin).
    const directed = new Set();
    const idx = mesh.indices;
    for (let t = 0; t < idx.length; t += 3) {
      for (let e = 0; e < 3; ++e) directed.add(idx[t + e] * 4294967296 + idx[t + (e + 1) % 3]);
    }
    const openEdges = [];
    for (const edge of directed) {
      const a = Math.floor(edge / 4294967296), b = edge % 4294967296;
      if (directed.has(b * 4294967296 + a)) continue;
      const mask = mesh.border[a] & mesh.border[b];
      openEdges.push({ from: vertexKeys.get(a) ?? `${name}#${a}`, to: vertexKeys.get(b) ?? `${name}#${b}`, mask });
    }
    for (const e of openEdges) {
      const k = `${e.from}>${e.to}`;
      this.openEdges.set(k, (this.openEdges.get(k) ?? 0) + 1);
    }
    this.chunks.set(name, { key: { ...mesh.key }, openEdges, vertexKeys, state: null, triangles: idx.length / 3 });
    this.#refreshAround(mesh.key);
  }

  // Forgets a chunk (unloaded); no-op for a key not held.
  remove(key) {
    const name = chunkName(key.x, key.y, key.z);
    const chunk = this.chunks.get(name);
    if (!chunk) return;
    for (const e of chunk.openEdges) {
      const k = `${e.from}>${e.to}`;
      const n = this.openEdges.get(k) - 1;
      if (n > 0) this.openEdges.set(k, n); else this.openEdges.delete(k);
    }
    for (const k of chunk.vertexKeys.values()) {
      const shared = this.normals.get(k);
      if (--shared.users === 0) this.normals.delete(k);
    }
    this.#setState(chunk, null);
    this.chunks.delete(name);
    this.#refreshAround(key);
  }

  // The chunk's seam state: {matched, cracks, outer}, or undefined if not held.
  state(key) { return this.chunks.get(chunkName(key.x, key.y, key.z))?.state ?? undefined; }

  #refreshAround(key) {
    for (let dx = -1; dx <= 1; ++dx) for (let dy = -1; dy <= 1; ++dy) for (let dz = -1; dz <= 1; ++dz) {
      const chunk = this.chunks.get(chunkName(key.x + dx, key.y + dy, key.z + dz));
      if (chunk) this.#setState(chunk, this.#evaluate(chunk));
    }
  }

  #evaluate(chunk) {
    const s = { matched: 0, cracks: 0, outer: 0, duplicates: 0 };
    for (const e of chunk.openEdges) {
      if ((this.openEdges.get(`${e.from}>${e.to}`) ?? 0) > 1) ++s.duplicates;
      if (this.openEdges.has(`${e.to}>${e.from}`)) { ++s.matched; continue; }
      const offsets = e.mask ? neighbourOffsets(e.mask) : [];
      const k = chunk.key;
      const allHeld = offsets.every(([dx, dy, dz]) => this.chunks.has(chunkName(k.x + dx, k.y + dy, k.z + dz)));
      if (allHeld) ++s.cracks; else ++s.outer;
    }
    return s;
  }

  // Keeps the totals: welded = chunks with a surface whose seams are all matched (at
  // least one matched edge, no crack, nothing pending), cracks = unmatched open edges
  // whose neighbours are all held.
  #setState(chunk, state) {
    const t = this.totals;
    const old = chunk.state;
    if (old) {
      t.matchedEdges -= old.matched;
      t.cracks -= old.cracks;
      t.duplicateEdges -= old.duplicates;
      if (old.matched > 0 && old.cracks === 0 && old.outer === 0) --t.welded;
    }
    chunk.state = state;
    if (state) {
      t.matchedEdges += state.matched;
      t.cracks += state.cracks;
      t.duplicateEdges += state.duplicates;
      if (state.matched > 0 && state.cracks === 0 && state.outer === 0) ++t.welded;
    }
  }
}
