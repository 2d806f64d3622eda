// The page's connection to cave-server: a WebSocket carrying one protobuf message per
// binary frame (protocol.proto, Transport), the handshake, and reconnection with
// exponential backoff.
//
// States reported to onState(state, detail):
//   "connecting"   a socket is opening or the Hello is out;
//   "open"         WorldInfo arrived (detail: the WorldInfo);
//   "unreachable"  the socket failed or closed before WorldInfo (detail: retry delay, ms);
//   "incompatible" the server speaks another protocol version (detail: its text);
//   "closed"       an open connection ended: Goodbye, a fatal Error, or the socket
//                  closed (detail: why); a reconnect follows.
// Every server message after WorldInfo goes to onMessage; a frame that does not parse
// closes the connection ("closed", "malformed message").
import { kProtocolVersion } from "./protocol_types.js";

// Backoff: first retry after kFirstDelayMs, doubling up to kMaxDelayMs, with up to
// 25 % jitter so that a restarted server is not hit by every page at once. A
// connection that reached "open" resets it.
const kFirstDelayMs = 250;
const kMaxDelayMs = 8000;

export class Connection {
  // `handlers`: {onState(state, detail), onMessage(ServerMessage), onBytes(n)}.
  // `encodings`: the mesh encodings offered in Hello, preferred first.
  constructor(url, protocol, handlers, encodings) {
    this.url = url;
    this.encodings = encodings;
    this.protocol = protocol;
    this.handlers = handlers;
    this.socket = null;
    this.world = null;
    this.delayMs = kFirstDelayMs;
    this.timer = null;
    this.attempts = 0;
  }

  start() {
    clearTimeout(this.timer);
    this.timer = null;
    this.world = null;
    ++this.attempts;
    this.handlers.onState("connecting", this.url);
    let socket;
    try {
      socket = new WebSocket(this.url);
    } catch (e) {
      this.#retry("unreachable", String(e));
      return;
    }
    socket.binaryType = "arraybuffer";
    this.socket = socket;
    socket.onopen = () => {
      this.send({ hello: { protocol_version: kProtocolVersion, client_name: "cave-viewer",
                           encodings: this.encodings } });
    };
    socket.onmessage = (event) => this.#onFrame(event.data);
    socket.onclose = (event) => {
      if (this.socket !== socket) return;
      this.socket = null;
      if (this.world) this.#retry("closed", this.closeReason ?? `connection closed (${event.code})`);
      else this.#retry(this.closeState ?? "unreachable", this.closeReason ?? "");
    };
    socket.onerror = () => {};  // onclose follows and says it
    this.closeReason = null;
    this.closeState = null;
  }

  get open() { return this.world !== null && this.socket?.readyState === WebSocket.OPEN; }

  // Sends one ClientMessage (a plain object); dropped when not connected.
  send(object) {
    if (this.socket?.readyState !== WebSocket.OPEN) return false;
    this.socket.send(this.protocol.encodeClient(object));
    return true;
  }

  #onFrame(data) {
    if (!(data instanceof ArrayBuffer)) return this.#drop("closed", "server sent a text frame");
    this.handlers.onBytes(data.byteLength);
    let message;
    try {
      message = this.protocol.decodeServer(new Uint8Array(data));
    } catch (e) {
      return this.#drop("closed", `server sent a malformed message (${e.message})`);
    }
    if (!this.world) {
      if (message.world_info) {
        const info = message.world_info;
        if (info.protocol_version !== kProtocolVersion) {
          return this.#drop("incompatible", `server speaks protocol version ${info.protocol_version}, this page ${kProtocolVersion}`);
        }
        this.world = info;
        this.delayMs = kFirstDelayMs;
        this.handlers.onState("open", info);
        return;
      }
      if (message.error) {
        const e = message.error;
        const incompatible = e.code === this.protocol.ErrorCode.ERROR_CODE_PROTOCOL_VERSION;
        return this.#drop(incompatible ? "incompatible" : "unreachable",
                          `server refused: ${this.protocol.errorName(e.code)} ${e.message}`);
      }
      return this.#drop("unreachable", "server answered Hello with something else than WorldInfo");
    }
    if (message.goodbye) this.closeReason = `server said goodbye (${message.goodbye.reason || "no reason"})`;
    if (message.error?.fatal) this.closeReason = `server closed the connection: ${this.protocol.errorName(message.error.code)} ${message.error.message}`;
    this.handlers.onMessage(message);
  }

  #drop(state, reason) {
    this.closeState = state;
    this.closeReason = reason;
    this.socket?.close();
  }

  #retry(state, reason) {
    const delay = Math.min(this.delayMs, kMaxDelayMs) * (1 + 0.25 * Math.random());
    this.delayMs = Math.min(this.delayMs * 2, kMaxDelayMs);
    this.world = null;
    this.handlers.onState(state, { reason, retryMs: Math.round(delay) });
    this.timer = setTimeout(() => this.start(), delay);
  }
}
