#include "proto/protobuf_logging.h"

#include <google/protobuf/stubs/logging.h>

namespace cave {

void SilenceProtobufLogging() {
  google::protobuf::SetLogHandler(nullptr);
}

}  // namespace cave
