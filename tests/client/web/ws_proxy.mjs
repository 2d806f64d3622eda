// A WebSocket relay between the page and cave-server's /ws that flips one byte in the
// mesh of the n-th chunk with a surface (its hash left as the server sent it): what a
// corrupting network would do. A meshopt chunk is decoded to its canonical bytes first
// and sent as canonical, so that the damage survives decoding and only the hash can
// catch it. Loopback only, on a free port.
import { meshoptReady, meshoptToCanonical } from "../../../client/web/src/chunk_meshopt.js";
import { importWeb } from "./browser.mjs";
import { protocol } from "./test_support.mjs";

// Resolves to {url (ws://.../ws), tampered: () => count, close()}.
export async function startTamperProxy(upstreamUrl, tamperChunk) {
  const { WebSocket, WebSocketServer } = (await importWeb("ws")).default;
  await meshoptReady;
  const E = protocol.MeshEncoding;
  const wss = new WebSocketServer({ host: "127.0.0.1", port: 0 });
  await new Promise((resolve) => wss.once("listening", resolve));
  let tampered = 0, surfaceChunks = 0;
  const tamper = (data) => {
    const m = protocol.decodeServer(data);
    if (!m.chunk || m.chunk.empty || m.chunk.mesh.length <= 32) return data;
    if (++surfaceChunks !== tamperChunk) return data;
    const mesh = Buffer.from(m.chunk.encoding === E.MESH_ENCODING_MESHOPT ? meshoptToCanonical(m.chunk.mesh) : m.chunk.mesh);
    m.chunk.encoding = E.MESH_ENCODING_CANONICAL;
    mesh[mesh.length - 5] ^= 0x01;  // the high byte of the last index: the hash must catch it
    m.chunk.mesh = mesh;
    ++tampered;
    return Buffer.from(protocol.ServerMessage.encode(m).finish());
  };
  wss.on("connection", (client) => {
    const server = new WebSocket(upstreamUrl);
    const pending = [];
    server.on("open", () => { for (const d of pending) server.send(d); pending.length = 0; });
    server.on("message", (data) => client.send(tamper(Buffer.from(data)), { binary: true }));
    server.on("close", () => client.close());
    server.on("error", () => client.close());
    client.on("message", (data) => (server.readyState === WebSocket.OPEN ? server.send(data) : pending.push(data)));
    client.on("close", () => server.close());
  });
  return {
    url: `ws://127.0.0.1:${wss.address().port}/ws`,
    tampered: () => tampered,
    close: () => new Promise((resolve) => {
      for (const c of wss.clients) c.terminate();
      wss.close(() => resolve());
    }),
  };
}
