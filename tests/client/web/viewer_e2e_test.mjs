// The viewer end to end: cave-server serving the built page (CAVE_WEB_ROOT) and /ws on
// its HTTP listener, and headless Chromium. The page must stream the spawn region, check every chunk's hash, weld the
// seams and draw a cave; report a tampered chunk; survive a server restart with the
// banner shown meanwhile; and say when the server is unreachable or incompatible.
// Figures (time to first picture and to the spawn region, frames per second while
// walking, bytes) are printed, never asserted: the machine is shared and the renderer
// is software.
import assert from "node:assert/strict";
import { writeFileSync } from "node:fs";
import { join } from "node:path";
import { after, before, test } from "node:test";
import { importWeb, launchBrowser, measurePicture, openPage, waitForStatus } from "./browser.mjs";
import { startTamperProxy } from "./ws_proxy.mjs";
import { env, protocol, startServer, tmpDir } from "./test_support.mjs";

const webRoot = env("CAVE_WEB_ROOT");
const out = tmpDir("viewer_e2e");
const kClear = [0x07, 0x09, 0x0c];  // scene.js kClearColour
const kMinChunks = 40;
const kTimeoutMs = 180000;

let browser, closeBrowser;
before(async () => ({ browser, close: closeBrowser } = await launchBrowser()));
after(async () => { await closeBrowser?.(); });

// cave-server with its HTTP listener serving the page and /ws (on `httpPort`, or any
// free port); resolves to the server of test_support.mjs with `url`, the page's.
async function startViewerServer(httpPort = 0) {
  const server = await startServer(["--http-port", String(httpPort), "--web-root", webRoot]);
  server.url = `http://127.0.0.1:${server.httpPort}/`;
  return server;
}

const spawnDone = `(s) => s.spawnCompleteMs !== null && s.chunksHashChecked >= ${kMinChunks} && s.chunksWelded >= 5 && s.firstPictureMs !== null`;

test("the page streams, checks, welds and draws the spawn region", { timeout: kTimeoutMs }, async () => {
  const server = await startViewerServer();
  const page = await openPage(browser, server.url);
  try {
    const s = await waitForStatus(page, spawnDone, kTimeoutMs - 30000, "spawn region");
    assert.equal(s.chunksMeshopt, s.chunksReceived, "the page asks for and decodes meshopt");
    assert.equal(s.hashMismatches, 0);
    assert.equal(s.decodeErrors, 0);
    assert.equal(s.cracks, 0);
    assert.equal(s.chunksHashChecked, s.chunksReceived);
    assert.deepEqual(s.errors, []);
    assert.equal(s.banner, null);
    assert.ok(s.triangles > 10000, `${s.triangles} triangles`);
    await new Promise((r) => setTimeout(r, 1500));  // a few frames with everything in
    const png = await page.screenshot({ type: "png" });
    writeFileSync(join(out, "viewer.png"), png);
    const picture = await measurePicture(browser, png, kClear);
    console.log(`picture ${JSON.stringify(picture)}`);
    assert.ok(picture.differingShare > 0.6, `only ${picture.differingShare} of the pixels are not the clear colour`);
    assert.ok(picture.shades >= 12, `only ${picture.shades} shades`);

    // Walk forward at least 5 s and until 5 m are behind (the page caps a frame's step at
    // 0.1 s, so on a loaded machine at a few frames per second 5 s cover less; 30 s is
    // the bound): frames per second in software rendering (a lower bound).
    const start = await page.evaluate(() => ({ frames: window.caveStatus.frames, t: performance.now(),
                                              p: window.caveStatus.position }));
    const distance = (p) => Math.hypot(...p.map((v, i) => v - start.p[i]));
    await page.keyboard.down("KeyW");
    await new Promise((r) => setTimeout(r, 5000));
    for (let waited = 5000; waited < 30000; waited += 250) {
      if (distance(await page.evaluate(() => window.caveStatus.position)) > 5) break;
      await new Promise((r) => setTimeout(r, 250));
    }
    await page.keyboard.up("KeyW");
    const end = await page.evaluate(() => ({ frames: window.caveStatus.frames, t: performance.now(),
                                            p: window.caveStatus.position, s: window.caveStatus }));
    const walked = distance(end.p);
    assert.ok(walked > 5, `walked ${walked} m`);
    const fps = ((end.frames - start.frames) * 1000) / (end.t - start.t);
    console.log(`figures: first picture ${s.firstPictureMs} ms, spawn region complete ${s.spawnCompleteMs} ms ` +
                `after navigation start (${s.chunksReceived} chunks, ${(s.bytesReceived / 1e6).toFixed(2)} MB, ` +
                `region latency ${s.lastRegionLatencyMs} ms); walking ${walked.toFixed(1)} m: ${fps.toFixed(1)} fps ` +
                `(SwiftShader, a lower bound); after the walk ${end.s.chunksReceived} chunks, ` +
                `${(end.s.bytesReceived / 1e6).toFixed(2)} MB received (meshes ${(end.s.meshBytes / 1e6).toFixed(2)} MB ` +
                `meshopt for ${(end.s.canonicalBytes / 1e6).toFixed(2)} MB canonical), ${end.s.chunksSkipped} skipped as held`);
    assert.deepEqual(page.errors, []);
  } finally {
    await page.close();
    await server.stop();
  }
});

test("a tampered chunk is reported and not drawn", { timeout: kTimeoutMs }, async () => {
  const server = await startViewerServer();
  const proxy = await startTamperProxy(`ws://127.0.0.1:${server.httpPort}/ws`, 3);
  const page = await openPage(browser, `${server.url}?ws=${proxy.url}`);
  try {
    const s = await waitForStatus(page, "(s) => s.spawnCompleteMs !== null", kTimeoutMs - 30000, "spawn region");
    assert.equal(proxy.tampered(), 1);
    assert.equal(s.hashMismatches, 1);
    assert.equal(s.chunksHashChecked, s.chunksReceived - 1);
    assert.equal(s.chunksHeld, s.chunksHashChecked);
    assert.match(s.banner, /hash mismatch/);
    writeFileSync(join(out, "viewer_tampered.png"), await page.screenshot({ type: "png" }));
  } finally {
    await page.close();
    await proxy.close();
    await server.stop();
  }
});

test("the page reconnects across a server restart, with the banner meanwhile", { timeout: kTimeoutMs }, async () => {
  let server = await startViewerServer();
  const port = server.httpPort;
  const page = await openPage(browser, server.url);
  try {
    const first = await waitForStatus(page, "(s) => s.spawnCompleteMs !== null", kTimeoutMs / 3, "spawn region");
    await server.stop();
    const down = await waitForStatus(page, "(s) => !s.connected && s.banner !== null", 30000, "banner after stop");
    assert.match(down.banner, /connection lost|unreachable/);
    writeFileSync(join(out, "viewer_reconnecting.png"), await page.screenshot({ type: "png" }));
    // Let at least one retry fail, then bring a server back.
    await waitForStatus(page, "(s) => /unreachable/.test(s.banner ?? '')", 30000, "a failed retry");
    server = await startViewerServer(port);  // the same address: the page's URL
    const back = await waitForStatus(page, `(s) => s.connects >= 2 && s.regionsCompleted > ${first.regionsCompleted}`,
                                     kTimeoutMs / 3, "reconnect");
    assert.equal(back.banner, null);
    assert.equal(back.hashMismatches, 0);
    // The chunks held across the restart are listed in the request: not sent again.
    assert.ok(back.chunksSkipped >= first.chunksHeld / 2, `${back.chunksSkipped} skipped of ${first.chunksHeld} held`);
  } finally {
    await page.close();
    await server.stop();
  }
});

test("an unreachable or incompatible server is shown in the banner", { timeout: kTimeoutMs }, async () => {
  const { WebSocketServer } = (await importWeb("ws")).default;
  // A server speaking protocol version 2: its WorldInfo says so.
  const wss = new WebSocketServer({ host: "127.0.0.1", port: 0 });
  await new Promise((r) => wss.once("listening", r));
  wss.on("connection", (ws) => ws.once("message", () => ws.send(protocol.ServerMessage.encode(
    { world_info: { protocol_version: 2, world_name: "future" } }).finish())));
  const server = await startViewerServer();
  const page = await browser.newPage();
  try {
    await page.goto(`${server.url}?ws=ws://127.0.0.1:${wss.address().port}/ws`);
    const s = await waitForStatus(page, "(s) => s.state === 'incompatible'", 30000, "incompatible");
    assert.match(s.banner, /server incompatible: server speaks protocol version 2, this page 1/);
    // Nothing listens on the port of a server just closed.
    const port = wss.address().port;
    await new Promise((r) => wss.close(r));
    await page.goto(`${server.url}?ws=ws://127.0.0.1:${port}/ws`);
    const u = await waitForStatus(page, "(s) => s.state === 'unreachable'", 30000, "unreachable");
    assert.match(u.banner, /server unreachable at ws:\/\/127\.0\.0\.1:\d+\/ws.*retrying in/);
  } finally {
    await page.close();
    await server.stop();
  }
});
