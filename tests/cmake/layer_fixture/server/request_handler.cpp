#include <asio/ip/tcp.hpp>  // forbidden: a request handler never sees a socket
#include "proto/protocol_convert.h"
#include "server/chunk_cache.h"
