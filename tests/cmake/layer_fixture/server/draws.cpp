#include <png.h>  // forbidden: libpng only where pictures are drawn
#include <asio.hpp>
#include "client/cli_args.h"  // forbidden: the server never includes the client
#include "common/chunk/chunk_generator.h"
#include "proto/frame_codec.h"
