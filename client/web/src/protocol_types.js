// The cave protocol's messages from protobufjs's JSON descriptor of
// proto/cave/protocol.proto, and the page's framing: one ClientMessage or ServerMessage
// per binary WebSocket message, no length prefix (protocol.proto, Transport).
import protobuf from "protobufjs/light.js";
import Long from "long";

// fixed64 fields (hashes) decode to Long, never to a lossy Number.
protobuf.util.Long = Long;
protobuf.configure();

// The protocol version this page speaks (Hello.protocol_version).
export const kProtocolVersion = 1;

// A fixed64 field (a Long from protobufjs) as an unsigned BigInt.
export function hashOf(long) {
  if (typeof long === "number") return BigInt(long);
  return (BigInt(long.high >>> 0) << 32n) | BigInt(long.low >>> 0);
}

// An unsigned BigInt as the Long protobufjs encodes into a fixed64 field.
export function longOf(big) {
  return new Long(Number(big & 0xffffffffn) | 0, Number(big >> 32n) | 0, true);
}

// Binds the descriptor's types. Returns {ClientMessage, ServerMessage, MeshEncoding,
// ErrorCode, ErrorScope (name -> value), errorName(code), encodeClient(object),
// decodeServer(bytes)}.
export function bindProtocol(descriptor) {
  const root = protobuf.Root.fromJSON(descriptor);
  const ClientMessage = root.lookupType("cave.pb.ClientMessage");
  const ServerMessage = root.lookupType("cave.pb.ServerMessage");
  const ErrorCode = root.lookupEnum("cave.pb.ErrorCode").values;
  const names = Object.fromEntries(
    Object.entries(ErrorCode).map(([name, value]) => [value, name.replace("ERROR_CODE_", "")]));
  return {
    ClientMessage,
    ServerMessage,
    MeshEncoding: root.lookupEnum("cave.pb.MeshEncoding").values,
    ErrorCode,
    ErrorScope: root.lookupEnum("cave.pb.ErrorScope").values,
    errorName: (code) => names[code] ?? `code ${code}`,
    // Serialises one ClientMessage given as a plain object ({hello: {...}}, ...);
    // throws on an object that does not fit the schema (a bug of the page).
    encodeClient(object) {
      const err = ClientMessage.verify(object);
      if (err) throw new Error(`bad client message: ${err}`);
      return ClientMessage.encode(ClientMessage.fromObject(object)).finish();
    },
    // Parses one ServerMessage; throws on bytes that are not one.
    decodeServer: (bytes) => ServerMessage.decode(bytes),
  };
}
