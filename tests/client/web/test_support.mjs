// What the viewer's node tests share: cave-server as a child process, the protocol
// bound from the .proto, and a TCP client speaking protobuf's delimited framing.
// Paths come from the environment ctest sets (tests/client/web/CMakeLists.txt):
// CAVE_SERVER_BIN, CAVE_PROTO_DIR, CAVE_WEB_ROOT, CAVE_TEST_TMPDIR.
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import net from "node:net";
import { join } from "node:path";
import { loadProtocolDescriptor } from "../../../client/web/proto_descriptor.mjs";
import { bindProtocol } from "../../../client/web/src/protocol_types.js";

export function env(name) {
  const value = process.env[name];
  if (!value) throw new Error(`${name} is not set (run through ctest)`);
  return value;
}

export const protocol = bindProtocol(loadProtocolDescriptor(env("CAVE_PROTO_DIR")));

export function tmpDir(name) {
  const dir = join(env("CAVE_TEST_TMPDIR"), name);
  mkdirSync(dir, { recursive: true });
  return dir;
}

// Starts cave-server on free loopback ports with `args` added; resolves to
// {proc, port, httpPort (null without --http-port), stop()} once it prints its
// listening lines. Rejects if it exits first or takes over 60 s.
export function startServer(args = []) {
  const proc = spawn(env("CAVE_SERVER_BIN"), ["--host", "127.0.0.1", "--port", "0", ...args],
                     { stdio: ["ignore", "pipe", "pipe"] });
  const wantHttp = args.includes("--http-port");
  let out = "", err = "";
  proc.stderr.on("data", (d) => { err += d; });
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => { proc.kill("SIGKILL"); reject(new Error("server did not start")); }, 60000);
    proc.on("exit", (code) => { clearTimeout(timer); reject(new Error(`server exited ${code}: ${err}`)); });
    const onData = (d) => {
      out += d;
      const tcp = /listening on 127\.0\.0\.1:(\d+)/.exec(out);
      const http = /http on 127\.0\.0\.1:(\d+)/.exec(out);
      if (tcp && (!wantHttp || http)) {
        clearTimeout(timer);
        proc.removeAllListeners("exit");
        proc.stdout.off("data", onData);
        proc.stdout.resume();  // keep draining: the stats line must not block the exit
        resolve({
          proc,
          port: Number(tcp[1]),
          httpPort: http ? Number(http[1]) : null,
          stop: () => stopProcess(proc),
        });
      }
    };
    proc.stdout.on("data", onData);
  });
}

// SIGTERM, then SIGKILL after 10 s; resolves once the process is gone.
export function stopProcess(proc) {
  if (proc.exitCode !== null || proc.signalCode !== null) return Promise.resolve();
  return new Promise((resolve) => {
    const timer = setTimeout(() => proc.kill("SIGKILL"), 10000);
    proc.on("exit", () => { clearTimeout(timer); resolve(); });
    proc.kill("SIGTERM");
  });
}

// A TCP connection in the delimited framing: send(object) and next() -> the next
// ServerMessage (rejects after `timeoutMs` or on close).
export async function connectTcp(port, timeoutMs = 30000) {
  const socket = net.connect(port, "127.0.0.1");
  await new Promise((resolve, reject) => { socket.once("connect", resolve); socket.once("error", reject); });
  let buffer = Buffer.alloc(0);
  const messages = [];
  const waiters = [];
  let closed = false;
  socket.on("data", (d) => {
    buffer = Buffer.concat([buffer, d]);
    for (;;) {
      let length = 0, shift = 0, at = 0;
      for (; at < buffer.length && at < 5; ++at) {
        length |= (buffer[at] & 0x7f) << shift;
        shift += 7;
        if (!(buffer[at] & 0x80)) break;
      }
      if (at >= buffer.length || buffer.length < at + 1 + length) break;
      messages.push(protocol.decodeServer(buffer.subarray(at + 1, at + 1 + length)));
      buffer = buffer.subarray(at + 1 + length);
    }
    while (waiters.length && messages.length) waiters.shift().resolve(messages.shift());
  });
  socket.on("close", () => { closed = true; while (waiters.length) waiters.shift().reject(new Error("closed")); });
  return {
    send(object) {
      const body = protocol.encodeClient(object);
      const prefix = [];
      for (let n = body.length; ; n >>>= 7) {
        if (n < 0x80) { prefix.push(n); break; }
        prefix.push((n & 0x7f) | 0x80);
      }
      socket.write(Buffer.concat([Buffer.from(prefix), body]));
    },
    next() {
      if (messages.length) return Promise.resolve(messages.shift());
      if (closed) return Promise.reject(new Error("closed"));
      return new Promise((resolve, reject) => {
        const timer = setTimeout(() => reject(new Error("no message in time")), timeoutMs);
        waiters.push({ resolve: (m) => { clearTimeout(timer); resolve(m); },
                       reject: (e) => { clearTimeout(timer); reject(e); } });
      });
    },
    close() { socket.destroy(); },
  };
}

// Hello (offering `encodings`, default none: canonical), then one sphere request around
// the world's spawn; resolves to {world, chunks: [Chunk], complete}.
export async function fetchAroundSpawn(port, radius, encodings = []) {
  const c = await connectTcp(port);
  try {
    c.send({ hello: { protocol_version: 1, client_name: "viewer-test", encodings } });
    const { world_info: world } = await c.next();
    c.send({ region: { request_id: 1, sphere: { centre: world.spawn, radius } } });
    const chunks = [];
    for (;;) {
      const m = await c.next();
      if (m.chunk) chunks.push(m.chunk);
      else if (m.complete) return { world, chunks, complete: m.complete };
      else throw new Error(`unexpected ${JSON.stringify(m.toJSON())}`);
    }
  } finally {
    c.close();
  }
}
