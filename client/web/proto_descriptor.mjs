// Reads proto/cave/protocol.proto (and what it imports) with protobufjs and returns its
// JSON descriptor: what build.mjs bundles into the page and what the node tests bind.
// Imports ("cave/world.proto") resolve against `protoDir`, as protoc's -I does for the
// C++ build. Throws on a missing or malformed .proto.
import { join } from "node:path";
import protobuf from "protobufjs";

export function loadProtocolDescriptor(protoDir) {
  const root = new protobuf.Root();
  root.resolvePath = (_origin, target) => join(protoDir, target);
  root.loadSync("cave/protocol.proto", { keepCase: true });
  root.resolveAll();
  return root.toJSON();
}

export const protocolFiles = (protoDir) =>
  [join(protoDir, "cave", "protocol.proto"), join(protoDir, "cave", "world.proto")];
