#include "common/mesh/mesh_writer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <vector>

namespace cave {
namespace {

constexpr uint64_t kMaxVertices = 0x7fffffff;  // PLY indices are int32

// Buffered output to one file that is removed again if anything fails.
class FileSink {
 public:
  explicit FileSink(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wb")) {
    if (!file_) errno_ = errno;
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  ~FileSink() {
    if (file_) std::fclose(file_);
  }

  void Append(const void* data, size_t size) {
    const auto* bytes = static_cast<const char*>(data);
    buffer_.insert(buffer_.end(), bytes, bytes + size);
    if (buffer_.size() >= (size_t{1} << 20)) Flush();
  }
  void Append(const std::string& text) { Append(text.data(), text.size()); }
  void AppendU32(uint32_t x) {
    const std::array<uint8_t, 4> le = {uint8_t(x), uint8_t(x >> 8), uint8_t(x >> 16),
                                       uint8_t(x >> 24)};
    Append(le.data(), le.size());
  }
  void AppendFloat(double x) { AppendU32(std::bit_cast<uint32_t>(static_cast<float>(x))); }

  // Flushes and closes; on any failure removes the file and explains why.
  Status Close() {
    Flush();
    if (file_) {
      if (std::fclose(file_) != 0 && errno_ == 0) errno_ = errno;
      file_ = nullptr;
      if (errno_ != 0) std::remove(path_.c_str());
    }
    if (errno_ != 0) return Unexpected("cannot write " + path_ + ": " + std::strerror(errno_));
    return OkStatus();
  }

 private:
  void Flush() {
    if (file_ && errno_ == 0 && !buffer_.empty() &&
        std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
      errno_ = errno != 0 ? errno : EIO;
    }
    buffer_.clear();
  }

  std::string path_;
  std::FILE* file_;
  int errno_ = 0;
  std::vector<char> buffer_;
};

Status WritePly(const Mesh& mesh, FileSink& sink) {
  const bool normals = !mesh.normals.empty();
  std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                       std::to_string(mesh.positions.size()) +
                       "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "element face " + std::to_string(mesh.triangles.size()) +
            "\nproperty list uchar int vertex_indices\nend_header\n";
  sink.Append(header);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int axis = 0; axis < 3; ++axis) sink.AppendFloat(mesh.positions[v][axis]);
    if (!normals) continue;
    for (int axis = 0; axis < 3; ++axis) sink.AppendFloat(mesh.normals[v][axis]);
  }
  for (const Triangle& t : mesh.triangles) {
    const uint8_t count = 3;
    sink.Append(&count, 1);
    for (uint32_t index : t) sink.AppendU32(index);
  }
  return sink.Close();
}

void AppendNumbers(std::string* line, const char* tag, const glm::dvec3& p) {
  *line = tag;
  for (int axis = 0; axis < 3; ++axis) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof(text), p[axis]);  // shortest
    *line += ' ';
    line->append(text, result.ptr);
  }
  *line += '\n';
}

Status WriteObj(const Mesh& mesh, FileSink& sink) {
  const bool normals = !mesh.normals.empty();
  std::string line;
  for (const glm::dvec3& p : mesh.positions) {
    AppendNumbers(&line, "v", p);
    sink.Append(line);
  }
  for (const glm::dvec3& n : mesh.normals) {
    AppendNumbers(&line, "vn", n);
    sink.Append(line);
  }
  for (const Triangle& t : mesh.triangles) {
    line = "f";
    for (uint32_t index : t) {
      const std::string one_based = std::to_string(uint64_t{index} + 1);
      line += ' ' + one_based;
      if (normals) line += "//" + one_based;
    }
    line += '\n';
    sink.Append(line);
  }
  return sink.Close();
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Reads "<prefix><decimal>" as a whole line; false if the line is anything else.
bool ParseCountLine(const std::string& line, const std::string& prefix, uint64_t* value) {
  if (line.compare(0, prefix.size(), prefix) != 0 || line.size() == prefix.size()) return false;
  const char* end = line.data() + line.size();
  const auto result = std::from_chars(line.data() + prefix.size(), end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

uint32_t ReadU32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
double ReadFloat(const uint8_t* p) {
  return std::bit_cast<float>(ReadU32(p));
}

}  // namespace

Status WriteMesh(const Mesh& mesh, const std::string& path) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    return Unexpected("cannot write " + path + ": " + std::to_string(mesh.normals.size()) +
                      " normals for " + std::to_string(mesh.positions.size()) + " vertices");
  }
  if (mesh.positions.size() > kMaxVertices) {
    return Unexpected("cannot write " + path + ": too many vertices");
  }
  for (const Triangle& t : mesh.triangles) {
    for (uint32_t index : t) {
      if (index >= mesh.positions.size()) {
        return Unexpected("cannot write " + path + ": triangle index " + std::to_string(index) +
                          " out of range");
      }
    }
  }
  FileSink sink(path);
  return EndsWith(path, ".obj") ? WriteObj(mesh, sink) : WritePly(mesh, sink);
}

Expected<Mesh> ReadPly(const std::string& path) {
  const auto fail = [&](const std::string& why) {
    return Unexpected("cannot read " + path + ": " + why);
  };
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return fail(std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t block[1 << 16];
  for (size_t n; (n = std::fread(block, 1, sizeof(block), file)) > 0;) {
    bytes.insert(bytes.end(), block, block + n);
  }
  const bool read_error = std::ferror(file) != 0;
  std::fclose(file);
  if (read_error) return fail("read error");

  // Header: lines up to "end_header\n", matched exactly against the layout we write.
  std::vector<std::string> lines;
  size_t pos = 0;
  while (lines.empty() || lines.back() != "end_header") {
    const auto newline = std::find(bytes.begin() + pos, bytes.end(), uint8_t{'\n'});
    if (newline == bytes.end() || lines.size() > 16) return fail("no PLY header");
    lines.emplace_back(bytes.begin() + pos, newline);
    pos = static_cast<size_t>(newline - bytes.begin()) + 1;
  }
  const std::string layout_error = "not the binary PLY layout of WriteMesh";
  if (lines.size() != 9 && lines.size() != 12) return fail(layout_error);
  const bool normals = lines.size() == 12;
  const std::string& vertex_line = lines[2];
  const std::string& face_line = lines[normals ? 9 : 6];
  std::vector<std::string> expected = {"ply",
                                       "format binary_little_endian 1.0",
                                       vertex_line,
                                       "property float x",
                                       "property float y",
                                       "property float z"};
  if (normals) {
    expected.insert(expected.end(),
                    {"property float nx", "property float ny", "property float nz"});
  }
  expected.insert(expected.end(),
                  {face_line, "property list uchar int vertex_indices", "end_header"});
  uint64_t vertex_count = 0, face_count = 0;
  if (lines != expected || !ParseCountLine(vertex_line, "element vertex ", &vertex_count) ||
      !ParseCountLine(face_line, "element face ", &face_count)) {
    return fail(layout_error);
  }
  if (vertex_count > kMaxVertices || face_count > kMaxVertices) return fail("counts too large");
  const uint64_t vertex_size = normals ? 24 : 12, face_size = 13;
  if (bytes.size() - pos != vertex_count * vertex_size + face_count * face_size) {
    return fail("size does not match the header's counts");
  }

  Mesh mesh;
  const uint8_t* p = bytes.data() + pos;
  mesh.positions.resize(vertex_count);
  if (normals) mesh.normals.resize(vertex_count);
  for (uint64_t v = 0; v < vertex_count; ++v, p += vertex_size) {
    mesh.positions[v] = {ReadFloat(p), ReadFloat(p + 4), ReadFloat(p + 8)};
    if (normals) mesh.normals[v] = {ReadFloat(p + 12), ReadFloat(p + 16), ReadFloat(p + 20)};
  }
  mesh.triangles.resize(face_count);
  for (uint64_t f = 0; f < face_count; ++f, p += face_size) {
    if (p[0] != 3) return fail("face " + std::to_string(f) + " is not a triangle");
    for (int k = 0; k < 3; ++k) {
      const uint32_t index = ReadU32(p + 1 + 4 * k);  // int32: negatives land >= 2^31
      if (index >= vertex_count) return fail("face " + std::to_string(f) + " index out of range");
      mesh.triangles[f][k] = index;
    }
  }
  return mesh;
}

}  // namespace cave
