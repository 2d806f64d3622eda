#include "common/protocol/messages.h"

namespace cave::protocol {

const char* ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kUnspecified:
      return "unspecified";
    case ErrorCode::kBadFrame:
      return "bad_frame";
    case ErrorCode::kFrameTooLarge:
      return "frame_too_large";
    case ErrorCode::kBadMessage:
      return "bad_message";
    case ErrorCode::kNotHandshaken:
      return "not_handshaken";
    case ErrorCode::kBadProtocolVersion:
      return "protocol_version";
    case ErrorCode::kBadRegion:
      return "bad_region";
    case ErrorCode::kTooManyChunks:
      return "too_many_chunks";
    case ErrorCode::kTooManyRequests:
      return "too_many_requests";
    case ErrorCode::kDuplicateRequest:
      return "duplicate_request";
    case ErrorCode::kTimeout:
      return "timeout";
    case ErrorCode::kShuttingDown:
      return "shutting_down";
    case ErrorCode::kServerFull:
      return "server_full";
    case ErrorCode::kInternal:
      return "internal";
    case ErrorCode::kUnknownRequest:
      return "unknown_request";
    case ErrorCode::kAlreadyHandshaken:
      return "already_handshaken";
  }
  return "unknown";
}

ErrorScope ScopeOf(ErrorCode code, bool fatal) {
  if (fatal) return ErrorScope::kConnection;
  switch (code) {
    case ErrorCode::kDuplicateRequest:
    case ErrorCode::kUnknownRequest:
    case ErrorCode::kAlreadyHandshaken:
    case ErrorCode::kBadMessage:
      return ErrorScope::kMessage;
    default:
      return ErrorScope::kRequest;
  }
}

}  // namespace cave::protocol
