// Builds the viewer into one static folder: index.html, viewer.js (three.js, protobufjs,
// hash-wasm, ... bundled by esbuild) and nothing else, so any static file server, and
// cave-server's --web-root, can serve it with no network access at run time.
//
// The protocol comes from proto/cave/protocol.proto, read here at build time by
// protobufjs and bundled as its JSON descriptor: the page decodes exactly the messages
// the C++ server is generated from, and a change of the .proto reaches the page on the
// next build.
//
// Usage: node build.mjs [--out DIR] [--proto-dir DIR]   (default out: ./dist)
import { mkdirSync, copyFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
// Imported here so that a missing `npm ci` gets a message that says what to run.
let esbuild, loadProtocolDescriptor, protocolFiles;
try {
  esbuild = await import("esbuild");
  ({ loadProtocolDescriptor, protocolFiles } = await import("./proto_descriptor.mjs"));
} catch (e) {
  console.error(`viewer: ${e.message}\nviewer: run scripts/install-deps.sh (npm ci in client/web)`);
  process.exit(1);
}

function argValue(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}

const out = resolve(argValue("--out", join(here, "dist")));
const protoDir = resolve(argValue("--proto-dir", join(here, "..", "..", "proto")));

// `import descriptor from "cave:protocol"` in src/ yields the descriptor.
const protocolPlugin = {
  name: "cave-protocol",
  setup(build) {
    build.onResolve({ filter: /^cave:protocol$/ }, (args) => ({ path: args.path, namespace: "cave" }));
    build.onLoad({ filter: /.*/, namespace: "cave" }, () => ({
      contents: JSON.stringify(loadProtocolDescriptor(protoDir)),
      loader: "json",
      watchFiles: protocolFiles(protoDir),
    }));
  },
};

mkdirSync(out, { recursive: true });
const result = await esbuild.build({
  entryPoints: [join(here, "src", "main.js")],
  bundle: true,
  format: "esm",
  target: "es2022",
  minify: true,
  sourcemap: false,
  legalComments: "linked",
  outfile: join(out, "viewer.js"),
  plugins: [protocolPlugin],
  metafile: true,
  logLevel: "warning",
});
copyFileSync(join(here, "src", "index.html"), join(out, "index.html"));
const bytes = Object.values(result.metafile.outputs).reduce((s, o) => s + o.bytes, 0);
console.log(`viewer: wrote ${out} (${(bytes / 1024).toFixed(0)} KiB of JavaScript)`);
