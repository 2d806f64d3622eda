// A test's own web front: a static file server for the built page and a relay at /ws
// that passes the protocol's messages between the page and cave-server, optionally
// tampering with one chunk on the way (one byte of its mesh flipped, its hash left as
// the server sent it). Loopback only, on a free port.
import { readFile } from "node:fs/promises";
import http from "node:http";
import net from "node:net";
import { extname, join, normalize } from "node:path";
import { importWeb } from "./browser.mjs";
import { protocol } from "./test_support.mjs";

const types = { ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8", ".txt": "text/plain" };

// Resolves to {url, port, tampered: () => count, close()}. `upstreamPort`: the server's
// TCP port (delimited framing). `tamperChunk`: flip a byte in the n-th (1-based) Chunk
// with a surface, or 0 for none.
export async function startWebFront(root, { upstreamPort, tamperChunk = 0 }) {
  const { WebSocketServer } = (await importWeb("ws")).default;
  let tampered = 0, surfaceChunks = 0;
  const server = http.createServer(async (req, res) => {
    const path = new URL(req.url, "http://x").pathname;
    const file = normalize(join(root, path === "/" ? "index.html" : path));
    if (!file.startsWith(root)) { res.writeHead(403).end(); return; }
    try {
      const body = await readFile(file);
      res.writeHead(200, { "Content-Type": types[extname(file)] ?? "application/octet-stream" }).end(body);
    } catch {
      res.writeHead(404).end("not found\n");
    }
  });
  const wss = new WebSocketServer({ noServer: true });
  server.on("upgrade", (req, socket, head) => {
    if (new URL(req.url, "http://x").pathname !== "/ws") { socket.destroy(); return; }
    wss.handleUpgrade(req, socket, head, (ws) => relay(ws));
  });
  const sockets = new Set();
  let upstream = upstreamPort;
  function relay(ws) {
    const tcp = net.connect(upstream, "127.0.0.1");
    sockets.add(tcp);
    let buffer = Buffer.alloc(0);
    tcp.on("data", (d) => {
      buffer = Buffer.concat([buffer, d]);
      for (;;) {
        let length = 0, shift = 0, at = 0;
        for (; at < buffer.length && at < 5; ++at) {
          length |= (buffer[at] & 0x7f) << shift;
          shift += 7;
          if (!(buffer[at] & 0x80)) break;
        }
        if (at >= buffer.length || buffer.length < at + 1 + length) break;
        let frame = buffer.subarray(at + 1, at + 1 + length);
        buffer = buffer.subarray(at + 1 + length);
        if (tamperChunk) frame = maybeTamper(frame);
        ws.send(frame, { binary: true });
      }
    });
    tcp.on("close", () => ws.close());
    tcp.on("error", () => ws.close());
    ws.on("message", (data) => {
      const body = Buffer.from(data);
      const prefix = [];
      for (let n = body.length; ; n >>>= 7) {
        if (n < 0x80) { prefix.push(n); break; }
        prefix.push((n & 0x7f) | 0x80);
      }
      tcp.write(Buffer.concat([Buffer.from(prefix), body]));
    });
    ws.on("close", () => tcp.destroy());
  }
  function maybeTamper(frame) {
    const m = protocol.decodeServer(frame);
    if (!m.chunk || m.chunk.empty || m.chunk.mesh.length <= 32) return frame;
    if (++surfaceChunks !== tamperChunk) return frame;
    const mesh = Buffer.from(m.chunk.mesh);
    mesh[mesh.length - 5] ^= 0x01;  // the high byte of the last index: hash must catch it
    m.chunk.mesh = mesh;
    ++tampered;
    return Buffer.from(protocol.ServerMessage.encode(m).finish());
  }
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const port = server.address().port;
  return {
    url: `http://127.0.0.1:${port}/`,
    port,
    tampered: () => tampered,
    setUpstream: (p) => { upstream = p; },
    close: () => new Promise((resolve) => {
      for (const s of sockets) s.destroy();
      for (const c of wss.clients) c.terminate();
      server.closeAllConnections?.();
      server.close(() => resolve());
    }),
  };
}
