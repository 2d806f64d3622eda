// The page's weld check against a real region: every seam edge finds its twin across
// the chunk faces (no cracks, some chunks fully welded); a border vertex moved by one
// fixed-point unit opens cracks; unloading everything leaves nothing counted.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { decodeCanonical, decodeOctahedral } from "../../../client/web/src/chunk_codec.js";
import { WeldIndex } from "../../../client/web/src/weld.js";
import { fetchAroundSpawn, startServer } from "./test_support.mjs";

let meshes;
before(async () => {
  const server = await startServer();
  try {
    meshes = (await fetchAroundSpawn(server.port, 32)).chunks.map((c) => decodeCanonical(c.mesh));
  } finally {
    await server.stop();
  }
});

function weldAll(list) {
  const weld = new WeldIndex();
  for (const m of list) {
    const normals = new Float32Array(3 * m.normals.length);
    for (let i = 0; i < m.normals.length; ++i) decodeOctahedral(m.normals[i], normals, 3 * i);
    weld.add(m, normals);
  }
  return weld;
}

test("a streamed region welds without cracks", () => {
  const weld = weldAll(meshes);
  assert.equal(weld.totals.cracks, 0);
  assert.equal(weld.totals.duplicateEdges, 0);
  assert.ok(weld.totals.welded >= 4, `only ${weld.totals.welded} chunks welded`);
  assert.ok(weld.totals.matchedEdges > 500, `only ${weld.totals.matchedEdges} seam edges`);
});

test("a border vertex off by one unit opens cracks", () => {
  const welded = weldAll(meshes).totals.welded;
  // A chunk welded all round: move its first border vertex that is on a seam.
  const index = weldAll(meshes);
  const target = meshes.find((m) => index.state(m.key)?.matched > 0 && index.state(m.key).outer === 0);
  const broken = { ...target, positions: target.positions.slice() };
  // An endpoint of an open edge (one whose reverse is not in the chunk).
  const edges = new Set();
  const idx = target.indices;
  for (let t = 0; t < idx.length; t += 3) for (let e = 0; e < 3; ++e) edges.add(`${idx[t + e]}>${idx[t + (e + 1) % 3]}`);
  const open = [...edges].find((e) => !edges.has(e.split(">").reverse().join(">")));
  const v = Number(open.split(">")[0]);
  broken.positions[3 * v] += 1;
  const weld = weldAll(meshes.map((m) => (m === target ? broken : m)));
  assert.ok(weld.totals.cracks > 0);
  assert.ok(weld.totals.welded < welded);
});

test("unloading every chunk leaves nothing counted", () => {
  const weld = weldAll(meshes);
  for (const m of meshes.slice().reverse()) weld.remove(m.key);
  assert.deepEqual(weld.totals, { welded: 0, cracks: 0, matchedEdges: 0, duplicateEdges: 0 });
  assert.equal(weld.openEdges.size, 0);
  assert.equal(weld.normals.size, 0);
});

test("shared vertices take the normal of the chunk that brought them first", () => {
  const weld = new WeldIndex();
  const seen = new Map();
  let shared = 0;
  for (const m of meshes) {
    const normals = new Float32Array(3 * m.normals.length);
    for (let i = 0; i < m.normals.length; ++i) decodeOctahedral(m.normals[i], normals, 3 * i);
    weld.add(m, normals);
    const S = m.chunkSize * 1024;
    for (let v = 0; v < m.border.length; ++v) {
      if (!m.border[v]) continue;
      const k = `${m.key.x * S + m.positions[3 * v]},${m.key.y * S + m.positions[3 * v + 1]},` +
                `${m.key.z * S + m.positions[3 * v + 2]},${m.copies[v]}`;
      const n = [...normals.slice(3 * v, 3 * v + 3)];
      if (seen.has(k)) { assert.deepEqual(n, seen.get(k)); ++shared; } else seen.set(k, n);
    }
  }
  assert.ok(shared > 100, `only ${shared} shared vertices`);
});
