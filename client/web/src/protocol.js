// The page's protocol: proto/cave/protocol.proto's descriptor, bundled by build.mjs,
// bound by protocol_types.js.
import descriptor from "cave:protocol";
import { bindProtocol } from "./protocol_types.js";

export const protocol = bindProtocol(descriptor);
