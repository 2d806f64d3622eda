#include <asio.hpp>  // forbidden: common/ never includes Asio
#include <glm/vec3.hpp>
