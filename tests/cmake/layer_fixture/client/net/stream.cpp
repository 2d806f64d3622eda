#include <asio.hpp>
#include "common/protocol/messages.h"
#include "proto/frame_codec.h"
