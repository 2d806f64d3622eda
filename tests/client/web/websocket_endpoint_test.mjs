// cave-server's /ws from a plain WebSocket client (the npm ws package): the page's
// transport speaks the same protocol as TCP, with the same answers to bad input
// (text, empty and oversized frames, garbage, requests before Hello), and the page and
// the health endpoints come from the same listener; connections are not bounded by
// the listener's threads.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { importWeb } from "./browser.mjs";
import { protocol, startServer } from "./test_support.mjs";

const { WebSocket } = (await importWeb("ws")).default;
let server;
before(async () => { server = await startServer(["--http-port", "0"]); });
after(async () => { await server?.stop(); });

// Opens /ws; resolves to {send(bytes or object), next() -> ServerMessage, closed}.
async function open() {
  const ws = new WebSocket(`ws://127.0.0.1:${server.httpPort}/ws`);
  await new Promise((resolve, reject) => { ws.once("open", resolve); ws.once("error", reject); });
  const messages = [], waiters = [];
  let closeCode = null;
  ws.on("message", (data, isBinary) => {
    assert.ok(isBinary, "the server sends binary frames only");
    messages.push(protocol.decodeServer(Buffer.from(data)));
    while (waiters.length && messages.length) waiters.shift()(messages.shift());
  });
  const closed = new Promise((resolve) => ws.on("close", (code) => { closeCode = code; resolve(code); }));
  return {
    ws,
    closed,
    closeCode: () => closeCode,
    send: (m) => ws.send(m instanceof Uint8Array || typeof m === "string" ? m : protocol.encodeClient(m)),
    next: () => (messages.length ? Promise.resolve(messages.shift()) :
      new Promise((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error("no message within 20 s")), 20000);
        waiters.push((m) => { clearTimeout(timer); resolve(m); });
      })),
  };
}

test("Hello, a region and a Ping over /ws, as over TCP", async () => {
  const c = await open();
  c.send({ hello: { protocol_version: 1, client_name: "ws-test" } });
  const { world_info: world } = await c.next();
  assert.equal(world.protocol_version, 1);
  c.send({ region: { request_id: 3, sphere: { centre: world.spawn, radius: 10 } } });
  let chunks = 0, complete;
  while (!complete) {
    const m = await c.next();
    if (m.chunk) { assert.equal(m.chunk.request_id, 3); ++chunks; } else complete = m.complete;
  }
  assert.equal(complete.chunks_sent, chunks);
  assert.ok(chunks > 0);
  c.send({ ping: { nonce: 42 } });
  assert.equal(Number((await c.next()).pong.nonce), 42);
  c.ws.close();
});

async function expectFatal(send, code) {
  const c = await open();
  send(c);
  const m = await c.next();
  assert.ok(m.error, `expected an Error, got ${JSON.stringify(m.toJSON())}`);
  assert.equal(m.error.code, code);
  assert.equal(m.error.fatal, true);
  assert.equal(await c.closed, 1000, "the server closes with status 1000 after a fatal error");
}

test("a text frame is BAD_FRAME and ends the connection", () =>
  expectFatal((c) => c.send("hello"), protocol.ErrorCode.ERROR_CODE_BAD_FRAME));

test("an empty frame is BAD_FRAME", () =>
  expectFatal((c) => c.send(new Uint8Array(0)), protocol.ErrorCode.ERROR_CODE_BAD_FRAME));

test("a frame over max_frame_bytes is FRAME_TOO_LARGE", () =>
  expectFatal((c) => c.send(new Uint8Array(64 * 1024 + 1)), protocol.ErrorCode.ERROR_CODE_FRAME_TOO_LARGE));

test("a request before Hello is NOT_HANDSHAKEN", () =>
  expectFatal((c) => c.send({ ping: { nonce: 1 } }), protocol.ErrorCode.ERROR_CODE_NOT_HANDSHAKEN));

test("garbage after Hello is BAD_MESSAGE, not fatal", async () => {
  const c = await open();
  c.send({ hello: { protocol_version: 1 } });
  await c.next();
  c.send(new Uint8Array([0xff, 0xff, 0xff]));
  const m = await c.next();
  assert.equal(m.error.code, protocol.ErrorCode.ERROR_CODE_BAD_MESSAGE);
  assert.equal(m.error.fatal, false);
  c.send({ ping: { nonce: 5 } });
  assert.equal(Number((await c.next()).pong.nonce), 5);
  c.ws.close();
});

test("the page, /healthz and /ws share the listener", async () => {
  const base = `http://127.0.0.1:${server.httpPort}`;
  const page = await fetch(`${base}/`);
  assert.equal(page.status, 200);
  assert.match(await page.text(), /<script type="module" src="viewer.js">/);
  const js = await fetch(`${base}/viewer.js`);
  assert.equal(js.status, 200);
  assert.ok((await js.arrayBuffer()).byteLength > 100000);
  assert.equal((await fetch(`${base}/healthz`)).status, 200);
  assert.equal((await fetch(`${base}/no-such-file`)).status, 404);
});

test("WebSocket connections hold no listener thread: 80 at once are all served", async () => {
  // The listener has four threads; the connections leave them once upgraded
  // (server/websocket_endpoint.h) and count only against max_connections (1024 here).
  const url = `ws://127.0.0.1:${server.httpPort}/ws`;
  const connect = () => new Promise((resolve) => {
    const ws = new WebSocket(url);
    ws.once("open", () => resolve(ws));
    ws.once("error", () => resolve(null));
  });
  const open = [];
  try {
    for (let i = 0; i < 80; ++i) {
      const ws = await connect();
      assert.ok(ws, `connection ${i} refused`);
      open.push(ws);
    }
    // Each one says Hello and gets WorldInfo: all are served, not just accepted.
    const answered = await Promise.all(open.map((ws) => new Promise((resolve) => {
      ws.once("message", (d) => resolve(protocol.decodeServer(Buffer.from(d)).world_info !== null));
      ws.send(protocol.encodeClient({ hello: { protocol_version: 1 } }));
    })));
    assert.ok(answered.every(Boolean));
    // And the HTTP routes still answer meanwhile.
    assert.equal((await fetch(`http://127.0.0.1:${server.httpPort}/healthz`)).status, 200);
  } finally {
    for (const ws of open) ws.terminate();
  }
});
