// The cave viewer: connects to cave-server's /ws, streams the chunks around the camera
// and draws them. URL parameters: ws (the WebSocket URL; default the page's own host's
// /ws), radius (metres of the requested sphere, default 40), mode (walk or orbit),
// pos=x,y,z and yaw (radians) to start somewhere else than the spawn, encoding=canonical
// to refuse the compressed mesh encoding (default: meshopt preferred).
//
// window.caveStatus is the page's state for people and tests (see `status` below);
// window.caveViewer offers setPose(position, yaw, pitch) and setMode(mode).
import { CameraControls } from "./controls.js";
import { initChunkHash } from "./chunk_hash.js";
import { meshoptReady } from "./chunk_meshopt.js";
import { Connection } from "./connection.js";
import { Hud } from "./hud.js";
import { protocol } from "./protocol.js";
import { CaveScene } from "./scene.js";
import { Streamer } from "./streamer.js";

const params = new URLSearchParams(location.search);
const wsUrl = params.get("ws") ?? `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws`;
const radius = Math.max(8, Math.min(200, Number(params.get("radius")) || 40));
const E = protocol.MeshEncoding;
const encodings = params.get("encoding") === "canonical" ? [E.MESH_ENCODING_CANONICAL]
  : [E.MESH_ENCODING_MESHOPT, E.MESH_ENCODING_CANONICAL];

const status = {
  state: "starting",          // connecting, open, unreachable, incompatible, closed
  connected: false,
  banner: null,
  url: wsUrl,
  connects: 0,                // times WorldInfo arrived
  chunksReceived: 0,          // Chunk messages
  chunksHashChecked: 0,       // ... whose hash matched their (decoded) canonical bytes
  chunksMeshopt: 0,           // ... that came in the meshopt encoding
  meshBytes: 0,               // Chunk.mesh bytes as received
  canonicalBytes: 0,          // ... and decoded to the canonical encoding
  hashMismatches: 0,
  decodeErrors: 0,            // unknown encoding, malformed bytes, wrong key
  chunksHeld: 0,
  chunksWelded: 0,            // chunks whose every seam edge found its twin (weld.js)
  weldedEdges: 0,
  cracks: 0,
  chunksSkipped: 0,           // held with the current hash: not sent again
  triangles: 0,
  bytesReceived: 0,           // WebSocket payload bytes
  messagesReceived: 0,
  requestsSent: 0,
  regionsCompleted: 0,
  lastRegionLatencyMs: null,
  errors: [],                 // server Errors: {code, message, requestId}
  firstPictureMs: null,       // from navigation start to the first frame with a surface
  spawnCompleteMs: null,      // ... to the RegionComplete of the spawn request
  frames: 0,
  fps: 0,
  mode: "walk",
  position: [0, 0, 0],
  world: null,
};
window.caveStatus = status;

const scene = new CaveScene(document.getElementById("view"), { fogNear: radius * 0.25, fogFar: radius * 1.05 });
const controls = new CameraControls(scene.camera, scene.renderer.domElement);
const hud = new Hud(status);
let streamer = null;
let placed = false;  // the camera has been put at the spawn (or at ?pos)

const connection = new Connection(wsUrl, protocol, {
  onBytes(n) { status.bytesReceived += n; ++status.messagesReceived; },
  onState(state, detail) {
    status.state = state;
    status.connected = state === "open";
    if (state === "open") {
      ++status.connects;
      streamer.onWorld(detail);
      if (!placed) placeCamera(detail);
      hud.setConnection(null);
    } else if (state === "connecting") {
      if (status.connects === 0 && !status.banner) hud.setConnection(`connecting to ${wsUrl} …`);
    } else {
      const retry = detail?.retryMs ? ` — retrying in ${(detail.retryMs / 1000).toFixed(1)} s` : "";
      const what = state === "incompatible" ? "server incompatible" :
        state === "unreachable" ? `server unreachable at ${wsUrl}` : "connection lost";
      hud.setConnection(`${what}${detail?.reason ? `: ${detail.reason}` : ""}${retry}`);
    }
  },
  onMessage(m) { streamer.onMessage(m); },
}, encodings);
streamer = new Streamer(protocol, connection, scene, status, (text, sticky) => hud.problem(text, sticky), { radius });

function placeCamera(world) {
  placed = true;
  const pos = params.get("pos")?.split(",").map(Number);
  const start = pos?.length === 3 && pos.every(Number.isFinite) ? pos : [world.spawn.x, world.spawn.y, world.spawn.z];
  controls.setPose(start, Number(params.get("yaw")) || 0);
  if (params.get("mode") === "orbit") controls.setMode("orbit");
}

// Until the user moves, and until the spawn region is complete, look along the longest
// open line of sight from the spawn, so that the first picture shows the chamber rather
// than the nearest wall.
let lastAim = 0, aimedComplete = false;
function aimAtOpenSpace(now) {
  if (controls.touched || params.has("yaw") || aimedComplete || status.triangles === 0 ||
      now - lastAim < 500) return;
  lastAim = now;
  aimedComplete = status.spawnCompleteMs !== null;
  const p = scene.camera.position.toArray();
  let best = controls.yaw, bestDistance = -1;
  for (let i = 0; i < 16; ++i) {
    const yaw = (i / 16) * 2 * Math.PI;
    const d = Math.min(scene.castRay(p, [-Math.sin(yaw), -0.15, -Math.cos(yaw)], radius), radius);
    if (d > bestDistance + 0.5) { best = yaw; bestDistance = d; }
  }
  controls.setPose(p, best, -0.15);
}

let last = performance.now(), fpsFrames = 0, fpsSince = last;
function frame(now) {
  const dt = Math.min(0.1, (now - last) / 1000);
  last = now;
  controls.update(dt);
  aimAtOpenSpace(now);
  const p = scene.camera.position;
  status.position = [p.x, p.y, p.z];
  status.mode = controls.mode;
  streamer.update(status.position);
  scene.render();
  ++status.frames;
  if (status.firstPictureMs === null && scene.triangles > 0) status.firstPictureMs = Math.round(performance.now());
  ++fpsFrames;
  if (now - fpsSince >= 1000) {
    status.fps = (fpsFrames * 1000) / (now - fpsSince);
    fpsFrames = 0;
    fpsSince = now;
  }
  hud.update();
  requestAnimationFrame(frame);
}

window.caveViewer = {
  setPose: (position, yaw, pitch) => { controls.touched = true; controls.setPose(position, yaw, pitch); },
  setMode: (mode) => controls.setMode(mode),
};
window.addEventListener("resize", () => scene.resize());

await Promise.all([initChunkHash(), meshoptReady]);
connection.start();
requestAnimationFrame(frame);
