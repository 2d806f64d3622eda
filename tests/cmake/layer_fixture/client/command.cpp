#include <asio.hpp>  // forbidden: Asio only in client/net
#include "client/net/stream_client.h"
#include "common/model/cave_model.h"
