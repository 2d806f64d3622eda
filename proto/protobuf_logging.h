// Protobuf's own logging. By default libprotobuf writes a stderr line for every parse
// problem it meets (for instance each string field with invalid UTF-8), so a peer that
// sends such messages could flood a server's log; our code reports parse failures
// itself. Call once at start-up, before any thread parses messages.
#pragma once

namespace cave {

void SilenceProtobufLogging();

}  // namespace cave
